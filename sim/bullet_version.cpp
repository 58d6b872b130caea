#include "sim/bullet_version.h"

#include <LinearMath/btScalar.h>

namespace graspcheck {

int BulletVersion() { return btGetVersion(); }

int BulletScalarBytes() { return static_cast<int>(sizeof(btScalar)); }

std::string BulletVersionString() {
  const int v = BulletVersion();
  return std::to_string(v / 100) + "." + std::to_string(v % 100) +
         (BulletScalarBytes() == 8 ? " (double precision)" : " (single precision)");
}

}  // namespace graspcheck
