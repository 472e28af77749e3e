// libFuzzer target: the equation compiler (expr::compile: lexer, parser, graph, tape). Any input
// must either compile or throw zs::Error; a compiled tape is evaluated once so the tape builder's
// output is exercised too. Nothing else may escape (no crash, no other exception, no UB).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "expr/expr.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const zs::expr::Tape tape =
        zs::expr::compile(text, zs::SourceLoc{"fuzz", 1, 1}, zs::expr::Params{{"a", 0.5}, {"b", 2.0}});
    volatile double v = tape.eval(0.25, -0.5, 1.5);
    (void)v;
    (void)tape.to_string();
  } catch (const zs::Error&) {
  }
  return 0;
}
