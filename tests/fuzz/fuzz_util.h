// Shared pieces of the fuzz targets (docs/fuzzing.md). Every target feeds bytes to one of
// graspcheck's readers exactly as a user's file would reach it: written to a file in a private
// temporary folder, then read through the public loader. A finding is anything the reader must
// never do on hostile bytes: a signal, a sanitizer report, an escaping exception, a hang, an
// allocation beyond libFuzzer's limit, or a broken promise checked by Require (an accepted
// input that violates the reader's documented result, an error without a message).
//
// The same sources build two ways: with libFuzzer (GRASPCHECK_FUZZ), where each is one fuzzer
// binary, and into `fuzz_replay` (every build), which runs the committed seeds and the crashing
// inputs kept under tests/fuzz/regressions/ as an ordinary CTest test.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "planner/error.h"

namespace graspcheck::fuzz {

using TargetFn = int (*)(const uint8_t* data, size_t size);
bool RegisterTarget(const char* name, TargetFn fn);

// This process's scratch folder (created once, removed at exit). Holds `work/`, where inputs
// are written, next to links to the bundled asset folders (objects, grippers, arms), so that a
// relative path such as "../objects/box.obj" in an input resolves as it does in assets/.
const std::string& ScratchDir();
const std::string& WorkDir();

// Links WorkDir()/<file name> to AssetDirectory()/asset (e.g. "grippers/parallel_jaw.urdf").
void LinkIntoWork(const std::string& asset);

// Writes `size` bytes to WorkDir()/name (replacing it) and returns the path.
std::string WriteInput(const std::string& name, const uint8_t* data, size_t size);
std::string WriteInput(const std::string& name, const std::string& text);

// Aborts with `what` (a finding) unless `ok`.
void Require(bool ok, const std::string& what);

// A failed read must say what is wrong: a non-empty message.
void RequireNamedError(const Error& e, const char* reader);

}  // namespace graspcheck::fuzz

// Defines one fuzz target: a libFuzzer entry point, or a named entry of fuzz_replay.
#ifdef GRASPCHECK_FUZZ_REPLAY
#define GRASPCHECK_FUZZ_TARGET(NAME)                                                                       \
  static int FuzzOne_##NAME(const uint8_t* data, size_t size);                                            \
  static const bool fuzz_registered_##NAME = ::graspcheck::fuzz::RegisterTarget(#NAME, FuzzOne_##NAME);  \
  static int FuzzOne_##NAME(const uint8_t* data, size_t size)
#else
#define GRASPCHECK_FUZZ_TARGET(NAME) extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
#endif
