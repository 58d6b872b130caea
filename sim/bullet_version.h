#pragma once
// What Bullet build graspcheck simulates with, for the records that make a run reproducible.
#include <string>

namespace graspcheck {

// Bullet's version as its header spells it (e.g. 324 for 3.24).
int BulletVersion();
// Size of btScalar in bytes: 8 when linked against bullet-float64, as graspcheck requires.
int BulletScalarBytes();
// "3.24 (double precision)".
std::string BulletVersionString();

}  // namespace graspcheck
