#include "eval_keys.hpp"

#include <cmath>
#include <sstream>

#include "host_io.hpp"

namespace fullact::eval {

namespace {

std::string rangeText(double lo, double hi) {
  std::ostringstream o;
  o << "[" << lo << ", " << hi << "]";
  return o.str();
}

}  // namespace

std::string quoted(const char* key) { return std::string("\"") + key + "\""; }

bool onlyKnownKeys(const nlohmann::json& line, const std::vector<const char*>& known,
                   std::string& why) {
  for (const auto& item : line.items()) {
    bool found = false;
    for (const char* k : known) {
      found = found || item.key() == k;
    }
    if (!found) {
      std::string list;
      for (const char* k : known) {
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      why = "unknown key \"" + board::echo(item.key()) + "\" (known here: " + list + ")";
      return false;
    }
  }
  return true;
}

bool number(const nlohmann::json& line, const char* key, bool optional, double fallback, double lo,
            double hi, double& out, std::string& why) {
  if (!line.contains(key)) {
    if (optional) {
      out = fallback;
      return true;
    }
    why = "missing key " + quoted(key);
    return false;
  }
  const nlohmann::json& v = line[key];
  if (!v.is_number()) {
    why = quoted(key) + " must be a number";
    return false;
  }
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi) {
    why = quoted(key) + " must be finite and within " + rangeText(lo, hi);
    return false;
  }
  out = d;
  return true;
}

bool numbers(const nlohmann::json& line, const char* key, double lo, double hi,
             std::vector<double>& out, std::string& why) {
  if (!line.contains(key)) {
    why = "missing key " + quoted(key);
    return false;
  }
  const nlohmann::json& v = line[key];
  if (!v.is_array() || v.size() != out.size()) {
    why = quoted(key) + " must be an array of " + std::to_string(out.size()) + " numbers";
    return false;
  }
  for (size_t i = 0; i < out.size(); ++i) {
    const nlohmann::json& e = v[i];
    const double d = e.is_number() ? e.get<double>() : std::nan("");
    if (!std::isfinite(d) || d < lo || d > hi) {
      why = quoted(key) + " must hold finite numbers within " + rangeText(lo, hi);
      return false;
    }
    out[i] = d;
  }
  return true;
}

}  // namespace fullact::eval
