// Command-line parsing for every graspcheck command, on CLI11 (docs/cli.md). CLI11 finds the
// flags and positionals; this class types and range-checks the values against the one table of
// settings (planner/settings.h) and turns every mistake into one named usage error (exit 2):
// unknown_flag (with "did you mean"), flag_repeated, bad_value, missing_value,
// missing_argument, too_many_arguments.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "planner/settings.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace graspcheck::cli {

class Parser {
 public:
  // `command` as typed ("plan", "render grasp"); `description` is printed under -h.
  Parser(const std::string& command, const std::string& description);
  ~Parser();
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;

  // Options. `names` as CLI11 spells them: "-o,--out". A value is written into the target only
  // when the flag is given, so targets keep their defaults otherwise.
  void Text(const std::string& names, std::string* value, const std::string& help, const std::string& value_name = "TEXT");
  void Int(const std::string& names, const IntSetting& s, int* value, const std::string& help = "");
  void Int(const std::string& names, const IntSetting& s, int64_t* value, const std::string& help = "");
  void Int(const std::string& names, const IntSetting& s, uint64_t* value, const std::string& help = "");
  void Real(const std::string& names, const RealSetting& s, double* value, const std::string& help = "");
  void Choice(const std::string& names, const ChoiceSetting& s, std::string* value, const std::string& help = "");
  // A switch: bare, or with an explicit true/false/1/0/yes/no/on/off after '='.
  void Flag(const std::string& names, bool* value, const std::string& help);
  // Positionals, in order. A list takes every remaining positional (at least `min`).
  void Positional(const std::string& name, std::string* value, const std::string& help, bool required = true);
  void Positionals(const std::string& name, std::vector<std::string>* values, const std::string& help, size_t min = 0);

  // Parses `args` (the words after the command). Returns -1 when the command should go on;
  // otherwise the exit code, after printing the help (0) or the named error (2).
  int Parse(const std::vector<std::string>& args);

  // Whether a flag (its long name, "--out") was given on the command line.
  bool Given(const std::string& long_name) const;

  // Every long flag name, for shell completion.
  std::vector<std::string> FlagNames() const;

 private:
  CLI::Option* Add(const std::string& names, const std::string& help, const std::string& value_name);
  struct Converter {
    CLI::Option* option;
    std::function<std::string(const std::string& text)> convert;  // returns "" or an error message
  };
  std::string command_;
  std::unique_ptr<CLI::App> app_;
  std::vector<Converter> converters_;
  std::vector<CLI::Option*> flags_;
  std::vector<CLI::Option*> positionals_;
  std::vector<std::pair<CLI::Option*, std::string>> required_;
};

// The flag name of a setting: "--" + key with '_' -> '-'.
std::string FlagName(const char* key);

// For `graspcheck completion`: while a sink is set, Parser::Parse records the command's flags
// into it and returns kExitOk without running the command.
void SetFlagSink(std::vector<std::string>* sink);

}  // namespace graspcheck::cli
