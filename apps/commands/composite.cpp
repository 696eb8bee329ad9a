// wrinkle composite --src A.png --dst B.png --func SRC,DST[,SRC_ALPHA,DST_ALPHA]
//                   --equation EQ[,EQ_ALPHA] [--constant r,g,b,a] -o OUT.png
#include <memory>

#include "command.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace composite_command {

struct Options {
  std::string src, dst, func, equation = "ADD", constant, output;
};

// Runs parse(text, state), naming the option in its error.
template <class Parse>
void parse_option(const char* option, const std::string& text, BlendState& state, Parse parse) {
  try {
    parse(text, state);
  } catch (const ArgumentError& e) {
    throw ArgumentError(std::string(option) + ": " + e.what());
  }
}

int run(const Options& o) {
  BlendState st;
  parse_option("--func", o.func, st, parse_blend_func);
  parse_option("--equation", o.equation, st, parse_blend_equations);
  if (!o.constant.empty()) parse_option("--constant", o.constant, st, parse_blend_constant);
  ImageInfo si, di;
  const Image src = read_image(o.src, &si), dst = read_image(o.dst, &di);
  const bool eight_bit = si.bits == 8 && di.bits == 8;
  write_output_image(o.output, composite(src, dst, st, eight_bit, o.src, o.dst),
                     eight_bit ? 8 : 16);
  return 0;
}

}  // namespace composite_command

Command add_composite(CLI::App& app) {
  using namespace composite_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("composite",
                                     "Blend two equal-sized images with one OpenGL blend state "
                                     "(8-bit PNGs use GL's 8-bit arithmetic)");
  sub->add_option("--src", o->src, "source image (PNG or EXR)")->required();
  sub->add_option("--dst", o->dst, "destination image (PNG or EXR)")->required();
  sub->add_option("--func", o->func, "SRC,DST[,SRC_ALPHA,DST_ALPHA], GL factor names without GL_")
      ->required();
  sub->add_option("--equation", o->equation,
                  "EQ[,EQ_ALPHA]: ADD, SUBTRACT, REVERSE_SUBTRACT, MIN, MAX")
      ->capture_default_str();
  sub->add_option("--constant", o->constant, "blend constant r,g,b,a");
  sub->add_option("-o,--output", o->output,
                  "output image (PNG: 8-bit for 8-bit inputs, else 16-bit; or EXR)")
      ->required();
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
