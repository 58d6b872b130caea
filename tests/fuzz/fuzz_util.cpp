#include "tests/fuzz/fuzz_util.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "planner/gripper.h"

namespace fs = std::filesystem;

namespace graspcheck::fuzz {

std::map<std::string, TargetFn>& Targets() {
  static std::map<std::string, TargetFn> targets;
  return targets;
}

bool RegisterTarget(const char* name, TargetFn fn) {
  Targets()[name] = fn;
  return true;
}

namespace {

std::string MakeScratch() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/graspcheck-fuzz-XXXXXX";
  if (!::mkdtemp(pattern.data())) {
    std::perror("graspcheck fuzz: mkdtemp");
    std::abort();
  }
  const fs::path dir(pattern);
  fs::create_directory(dir / "work");
  const fs::path assets = fs::absolute(AssetDirectory());
  for (const char* sub : {"objects", "grippers", "arms"}) {
    std::error_code ec;
    fs::create_directory_symlink(assets / sub, dir / sub, ec);
  }
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(ScratchDir(), ec);  // removes the links, never what they point to
  });
  return dir.string();
}

}  // namespace

// Never destroyed: the exit handler that removes the folder runs after static destructors.
const std::string& ScratchDir() {
  static const std::string* dir = new std::string(MakeScratch());
  return *dir;
}

const std::string& WorkDir() {
  static const std::string* dir = new std::string(ScratchDir() + "/work");
  return *dir;
}

void LinkIntoWork(const std::string& asset) {
  const fs::path target = fs::absolute(fs::path(AssetDirectory()) / asset);
  std::error_code ec;
  fs::create_symlink(target, fs::path(WorkDir()) / target.filename(), ec);
  Require(!ec, "cannot link " + target.string() + " into " + WorkDir() + ": " + ec.message());
}

std::string WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = WorkDir() + "/" + name;
  std::error_code ec;
  fs::remove(path, ec);  // never write through a link into the asset folder
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  Require(static_cast<bool>(out), "cannot write the input to " + path);
  return path;
}

std::string WriteInput(const std::string& name, const std::string& text) {
  return WriteInput(name, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

void Require(bool ok, const std::string& what) {
  if (ok) return;
  std::fprintf(stderr, "graspcheck fuzz finding: %s\n", what.c_str());
  std::abort();
}

void RequireNamedError(const Error& e, const char* reader) {
  Require(!e.message.empty(), std::string(reader) + " failed with an empty message (code " + ErrorCodeName(e.code) + ")");
}

}  // namespace graspcheck::fuzz
