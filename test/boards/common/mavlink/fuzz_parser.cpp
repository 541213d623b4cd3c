// libFuzzer target: the MAVLink parser on arbitrary bytes (parser_property.hpp says what must
// hold).
#include "parser_property.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)fullact::mavlink::test::checkParserOn(data, size);
  return 0;
}
