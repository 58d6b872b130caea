#include "validation/cli/parse.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "validation/cli/command.h"

namespace graspcheck::cli {
namespace {

std::vector<std::string>* g_flag_sink = nullptr;

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

bool LooksLikeFlag(const std::string& word) {
  if (word.size() < 2 || word[0] != '-') return false;
  // "-1", "-0.5": a negative number, not a flag.
  return !(std::isdigit(static_cast<unsigned char>(word[1])) || word[1] == '.');
}

// "true"/"false" for a switch's value, or "" when it is not one.
std::string SwitchValue(std::string v) {
  std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* t : {"true", "1", "yes", "on"})
    if (v == t) return "true";
  for (const char* f : {"false", "0", "no", "off"})
    if (v == f) return "false";
  return "";
}

std::string LongName(const CLI::Option* o) {
  return o->get_lnames().empty() ? "-" + o->get_snames().front() : "--" + o->get_lnames().front();
}

}  // namespace

std::string FlagName(const char* key) {
  std::string f = std::string("--") + key;
  std::replace(f.begin(), f.end(), '_', '-');
  return f;
}

void SetFlagSink(std::vector<std::string>* sink) { g_flag_sink = sink; }

Parser::Parser(const std::string& command, const std::string& description)
    : command_(command), app_(std::make_unique<CLI::App>(description, "graspcheck " + command)) {
  app_->allow_extras(true);
  app_->set_help_flag("-h,--help", "print this help and exit");
}

Parser::~Parser() = default;

CLI::Option* Parser::Add(const std::string& names, const std::string& help, const std::string& value_name) {
  CLI::Option* o = app_->add_option(names, help);
  o->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  o->type_name(value_name);
  return o;
}

void Parser::Text(const std::string& names, std::string* value, const std::string& help, const std::string& value_name) {
  converters_.push_back({Add(names, help, value_name), [value](const std::string& text) {
                           *value = text;
                           return std::string();
                         }});
}

namespace {
template <typename T>
std::function<std::string(const std::string&)> IntConverter(const IntSetting& s, T* value, std::string name) {
  return [s, value, name](const std::string& text) {
    auto v = ParseSetting(s, text, name);
    if (!v) return v.error().message;
    *value = static_cast<T>(*v);
    return std::string();
  };
}

std::string SettingHelp(const std::string& help, const char* doc, const std::string& range, const char* unit,
                        const std::string& default_text) {
  std::string h = help.empty() ? doc : help;
  h += " [" + range + (*unit ? std::string(" ") + unit : "") + "; default " + default_text + "]";
  return h;
}

std::string DefaultText(const IntSetting& s) {
  return s.default_value < s.min ? "none" : std::to_string(s.default_value);
}
std::string DefaultText(const RealSetting& s) {
  if (!CheckSetting(s, s.default_value, "").ok()) return "none";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", s.default_value);
  return buf;
}
}  // namespace

void Parser::Int(const std::string& names, const IntSetting& s, int* value, const std::string& help) {
  // Every int row fits an int; the seed (int64) has its own overloads.
  if (s.max > INT_MAX || s.min < INT_MIN) std::abort();
  CLI::Option* o = Add(names, SettingHelp(help, s.doc, RangeText(s), s.unit, DefaultText(s)), "INT");
  converters_.push_back({o, IntConverter(s, value, LongName(o))});
}

void Parser::Int(const std::string& names, const IntSetting& s, int64_t* value, const std::string& help) {
  CLI::Option* o = Add(names, SettingHelp(help, s.doc, RangeText(s), s.unit, DefaultText(s)), "INT");
  converters_.push_back({o, IntConverter(s, value, LongName(o))});
}

void Parser::Int(const std::string& names, const IntSetting& s, uint64_t* value, const std::string& help) {
  if (s.min < 0) std::abort();
  CLI::Option* o = Add(names, SettingHelp(help, s.doc, RangeText(s), s.unit, DefaultText(s)), "INT");
  converters_.push_back({o, IntConverter(s, value, LongName(o))});
}

void Parser::Real(const std::string& names, const RealSetting& s, double* value, const std::string& help) {
  CLI::Option* o = Add(names, SettingHelp(help, s.doc, RangeText(s), s.unit, DefaultText(s)), "NUMBER");
  const std::string name = LongName(o);
  converters_.push_back({o, [s, value, name](const std::string& text) {
                           auto v = ParseSetting(s, text, name);
                           if (!v) return v.error().message;
                           *value = *v;
                           return std::string();
                         }});
}

void Parser::Choice(const std::string& names, const ChoiceSetting& s, std::string* value, const std::string& help) {
  std::string choices = s.choices;
  std::replace(choices.begin(), choices.end(), ',', '|');
  CLI::Option* o = Add(names, (help.empty() ? std::string(s.doc) : help) + " [default " + s.default_value + "]", choices);
  const std::string name = LongName(o);
  converters_.push_back({o, [s, value, name](const std::string& text) {
                           auto v = ParseSetting(s, text, name);
                           if (!v) return v.error().message;
                           *value = *v;
                           return std::string();
                         }});
}

void Parser::Flag(const std::string& names, bool* value, const std::string& help) {
  CLI::Option* o = app_->add_flag(names, help);
  o->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  const std::string name = LongName(o);
  flags_.push_back(o);
  converters_.push_back({o, [value, name](const std::string& text) {
                           const std::string v = SwitchValue(text);
                           if (v.empty())
                             return name + " takes no value, or one of true, false, 1, 0, yes, no, on, off; got '" + text + "'";
                           *value = v == "true";
                           return std::string();
                         }});
}

void Parser::Positional(const std::string& name, std::string* value, const std::string& help, bool required) {
  CLI::Option* o = app_->add_option(name, *value, help);
  positionals_.push_back(o);
  if (required) required_.push_back({o, name + " (" + help + ")"});
}

void Parser::Positionals(const std::string& name, std::vector<std::string>* values, const std::string& help, size_t min) {
  CLI::Option* o = app_->add_option(name, *values, help);
  positionals_.push_back(o);
  if (min > 0) required_.push_back({o, name + " (" + help + ")"});
}

bool Parser::Given(const std::string& long_name) const {
  for (const CLI::Option* o : app_->get_options())
    for (const auto& l : o->get_lnames())
      if ("--" + l == long_name) return o->count() > 0;
  return false;
}

std::vector<std::string> Parser::FlagNames() const {
  std::vector<std::string> names;
  for (const CLI::Option* o : app_->get_options()) {
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
  }
  return names;
}

int Parser::Parse(const std::vector<std::string>& args) {
  if (g_flag_sink) {
    for (auto& n : FlagNames()) g_flag_sink->push_back(n);
    return kExitOk;
  }
  const std::string hint = "\n(`graspcheck " + command_ + " -h` lists the flags)";
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app_->parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app_->help().c_str());
    return kExitOk;
  } catch (const CLI::ArgumentMismatch& e) {
    std::string what = e.what();
    const std::string flag = what.substr(0, what.find(':'));
    return Fail(kExitUsage, "missing_value: " + flag + " needs a value" + hint);
  } catch (const CLI::ParseError& e) {
    return Fail(kExitUsage, std::string("bad_value: ") + e.what() + hint);
  }
  // Unknown flags first (their values may have landed among the positionals), then extra words.
  for (const std::string& word : app_->remaining()) {
    if (!LooksLikeFlag(word)) continue;
    const std::string flag = word.substr(0, word.find('='));
    std::string best;
    size_t best_distance = SIZE_MAX;
    for (const std::string& known : FlagNames()) {
      if (known.size() < 3) continue;
      const size_t d = known.rfind(flag, 0) == 0 ? 0 : EditDistance(flag, known);
      if (d < best_distance) best_distance = d, best = known;
    }
    const bool close = best_distance <= std::max<size_t>(2, flag.size() / 4);
    return Fail(kExitUsage, "unknown_flag: unknown flag " + flag + (close ? " (did you mean " + best + "?)" : "") + hint);
  }
  for (const std::string& word : app_->remaining())
    return Fail(kExitUsage, "too_many_arguments: unexpected argument '" + word + "'" + hint);
  for (const CLI::Option* o : app_->get_options()) {
    if (o->get_positional() || o->count() <= 1) continue;
    return Fail(kExitUsage, "flag_repeated: " + LongName(o) + " is given " + std::to_string(o->count()) +
                                " times; give it once" + hint);
  }
  for (const auto& [o, name] : required_)
    if (o->count() == 0) return Fail(kExitUsage, "missing_argument: " + command_ + " needs " + name + hint);
  for (const Converter& c : converters_) {
    if (c.option->count() == 0) continue;
    const auto& results = c.option->results();
    if (const std::string error = c.convert(results.empty() ? "true" : results.front()); !error.empty())
      return Fail(kExitUsage, "bad_value: " + error + hint);
  }
  return -1;
}

}  // namespace graspcheck::cli
