// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "cli.hpp"

#include <surfel_nav/errors.hpp>
#include <surfel_nav/version.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace surfel_nav::tools {

void configureApp(CLI::App& app, const std::string& description, const std::string& exit_codes) {
  app.description(description + "\n");
  app.set_version_flag("--version", std::string("surfel_nav ") + SURFEL_NAV_VERSION_STRING,
                       "Print the version and exit");
  app.footer("Exit status:\n" + exit_codes +
             "Errors are one line on stderr starting with \"error: \"; warnings start with \"warning: \".\n"
             "surfel_nav " SURFEL_NAV_VERSION_STRING
             " - surfel traversability maps and OMPL planning on point clouds.");
  app.get_formatter()->column_width(34);
}

std::string oneLine(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\n' || c == '\r') {
      while (!out.empty() && out.back() == ' ') out.pop_back();
      if (!out.empty() && i + 1 < s.size()) out += "; ";
    } else {
      out += c == '\t' ? ' ' : c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

int guardedMain(const char* /*tool*/, const std::function<int()>& body) {
  const auto fail = [](const std::string& what) {
    std::cerr << "error: " << oneLine(what) << std::endl;
    return static_cast<int>(kExitFailure);
  };
  try {
    return body();
  } catch (const CLI::Success&) {
    return kExitOk;  // --help / --version, already printed
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return kExitOk;
    return fail(std::string(e.what()) + " (see --help)");
  } catch (const surfel_nav::Error& e) {
    return fail(e.what());
  } catch (const UsageError& e) {
    return fail(e.what());
  } catch (const std::bad_alloc&) {
    return fail("out of memory");
  } catch (const std::exception& e) {
    return fail(e.what());
  } catch (...) {
    return fail("unknown exception");
  }
}

void parseArgs(CLI::App& app, int argc, char** argv, const std::vector<std::string>& numeric_options) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    bool joined = false;
    for (const auto& opt : numeric_options) {
      if (a == opt && i + 1 < argc) {
        const std::string next = argv[i + 1];
        if (next.size() >= 2 && next[0] == '-' &&
            (std::isdigit(static_cast<unsigned char>(next[1])) || next[1] == '.')) {
          args.push_back(a + "=" + next);
          ++i;
          joined = true;
        }
        break;
      }
    }
    if (!joined) args.push_back(a);
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them in reverse order
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    std::cout << app.help();
    throw CLI::Success();
  } catch (const CLI::CallForAllHelp& e) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    throw CLI::Success();
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << std::endl;
    throw CLI::Success();
  }
}

double parseDouble(const std::string& text, const std::string& what) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (text.empty() || end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v) ||
      std::isspace(static_cast<unsigned char>(text[0])))
    throw UsageError(what + ": expected a finite number, got '" + text + "'");
  return v;
}

double parsePositiveSeconds(const std::string& text, const std::string& what) {
  const double v = parseDouble(text, what);
  if (!(v > 0.0)) throw UsageError(what + ": expected a time in seconds > 0, got '" + text + "'");
  return v;
}

std::uint32_t parseSeed(const std::string& text, const std::string& what) {
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  unsigned long long v = 0;
  if (digits && text.size() <= 10) v = std::strtoull(text.c_str(), nullptr, 10);
  if (!digits || text.size() > 10 || v < 1 || v > 0xffffffffULL)
    throw UsageError(what + ": expected an integer seed in [1, 4294967295], got '" + text + "'");
  return static_cast<std::uint32_t>(v);
}

Eigen::Vector4d parsePose(const std::string& text, const std::string& what) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : text) {
    if (c == ',') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  if (parts.size() != 3 && parts.size() != 4)
    throw UsageError(what + ": expected x,y,z or x,y,z,yaw (metres, yaw in radians), got '" + text + "'");
  Eigen::Vector4d p(0, 0, 0, 0);
  static const char* names[] = {"x", "y", "z", "yaw"};
  for (std::size_t k = 0; k < parts.size(); ++k) {
    try {
      p[static_cast<int>(k)] = parseDouble(parts[k], "");
    } catch (const UsageError&) {
      throw UsageError(what + ": " + names[k] + " is not a finite number in '" + text +
                       "' (expected x,y,z or x,y,z,yaw)");
    }
  }
  return p;
}

}  // namespace surfel_nav::tools
