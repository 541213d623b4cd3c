// The library's error idiom: a call that can be refused returns a Result. [[nodiscard]]: a refusal
// cannot be dropped silently; code that really does not care says so with a (void) cast.
// The message is a static string (no allocation), and names the parameter or input at fault.
#pragma once

namespace fullact {

struct [[nodiscard]] Result {
  bool ok{true};
  const char* message{""};
  static constexpr Result success() { return {true, ""}; }
  static constexpr Result failure(const char* why) { return {false, why}; }
  explicit constexpr operator bool() const { return ok; }
};

}  // namespace fullact
