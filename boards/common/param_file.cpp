#include "param_file.hpp"

#include "host_io.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

namespace fullact::board {

ParamFileResult loadParamString(ParameterStore& store, const std::string& text,
                                const std::string& origin, const ParamLoadOptions& options) {
  ParamFileResult out;
  ParamLoadError err;
  const Result r = loadParamsText(store, text.data(), text.size(), &err, options, &out.applied);
  if (!r) {
    out.ok = false;
    std::ostringstream msg;
    msg << echo(origin, 256);
    if (err.line > 0) {
      msg << ":" << err.line;
    }
    msg << ": " << r.message;
    if (err.name[0] != '\0') {
      msg << " (" << echo(err.name) << ")";
    }
    out.error = msg.str();
  }
  return out;
}

ParamFileResult loadParamFile(ParameterStore& store, const std::string& path,
                              const ParamLoadOptions& options) {
  std::string text;
  std::string why;
  if (!readInputFile(path, text, why)) {
    return {false, why, 0};
  }
  return loadParamString(store, text, path, options);
}

std::string paramsToString(const ParameterStore& store, const ParamWriteOptions& options) {
  size_t needed = 0;
  (void)writeParamsText(store, nullptr, 0, &needed, options);  // sizing: refused by design
  std::string s(needed + 1, '\0');
  (void)writeParamsText(store, s.data(), s.size(), &needed, options);  // sized to fit
  s.resize(needed);
  return s;
}

ParamFileResult saveParamFile(const ParameterStore& store, const std::string& path,
                              const ParamWriteOptions& options) {
  OutputFile out;
  std::string why;
  if (!out.open(path, why) || !out.write(paramsToString(store, options), why) || !out.commit(why)) {
    return {false, why, 0};
  }
  return {true, "", kParamCount};
}

namespace {

std::string formatNumber(ParamType type, float v) {
  char buf[32];
  if (type == ParamType::INT32) {
    std::snprintf(buf, sizeof(buf), "%ld", static_cast<long>(v));
  } else {
    std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
  }
  return buf;
}

// Markdown table cells must not contain '|' or newlines.
std::string cell(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') {
      o += "\\|";
    } else if (c == '\n') {
      o += ' ';
    } else {
      o += c;
    }
  }
  return o;
}

std::string enumText(const char* e) {
  std::string s(e);
  std::string o;
  size_t start = 0;
  while (start < s.size()) {
    size_t end = s.find(';', start);
    if (end == std::string::npos) {
      end = s.size();
    }
    const std::string item = s.substr(start, end - start);
    const size_t colon = item.find(':');
    if (!o.empty()) {
      o += "<br>";
    }
    o += (colon == std::string::npos)
             ? item
             : "`" + item.substr(0, colon) + "`: " + item.substr(colon + 1);
    start = end + 1;
  }
  return o;
}

}  // namespace

std::string renderParameterDocs() {
  std::map<std::string, std::vector<size_t>> groups;
  for (size_t i = 0; i < kParamCount; ++i) {
    groups[kParamMeta[i].group].push_back(i);
  }
  std::ostringstream o;
  o << "# Parameter reference\n\n"
    << "<!-- Generated from include/fullact/parameters/defs/*.def by fullact_param_docs; do not "
       "edit.\n"
    << "     Regenerate: build/<dir>/boards/common/fullact_param_docs docs/parameters.md -->\n\n"
    << "Every FullAct parameter, with PX4's names where PX4 has the parameter. Normalized thrust "
    << "(`norm`): 1 = the maximum collective thrust, the same unit on every axis. Angles are in "
    << "degrees here and radians in the code. Parameter files use QGroundControl's `.params` "
    << "format (MAV_PARAM_TYPE 6 = INT32, 9 = REAL32).\n\n"
    << kParamCount << " parameters in " << groups.size() << " groups.\n";
  for (const auto& [group, ids] : groups) {
    std::vector<size_t> sorted = ids;
    std::sort(sorted.begin(), sorted.end(), [](size_t a, size_t b) {
      return std::string(kParamMeta[a].name) < std::string(kParamMeta[b].name);
    });
    o << "\n## " << group << "\n\n"
      << "Name | Description | Min > Max | Default | Unit\n"
      << "--- | --- | --- | --- | ---\n";
    for (size_t i : sorted) {
      const ParamMeta& m = kParamMeta[i];
      std::string desc = std::string("<strong>") + m.short_desc + "</strong>";
      if (m.long_desc[0] != '\0') {
        desc += "<p>" + std::string(m.long_desc) + "</p>";
      }
      if (m.enum_values[0] != '\0') {
        desc += "<p>Values:<br>" + enumText(m.enum_values) + "</p>";
      }
      desc += (m.type == ParamType::INT32) ? " (INT32)" : " (FLOAT)";
      o << "<a id=\"" << m.name << "\"></a>`" << m.name << "` | " << cell(desc) << " | "
        << formatNumber(m.type, m.min) << " > " << formatNumber(m.type, m.max) << " | "
        << formatNumber(m.type, m.default_value) << " | " << cell(m.unit) << "\n";
    }
  }
  return o.str();
}

}  // namespace fullact::board
