// wrinkle average A.png B.png [C.png …] -o OUT.png
#include <cstdio>
#include <memory>
#include <vector>

#include "command.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace average_command {

struct Options {
  std::vector<std::string> inputs;
  std::string output;
};

// The mean of n equal-sized images, each weighted 1/n (GL's 8-bit arithmetic when all are
// 8-bit PNGs).
int run(const Options& o) {
  if (o.inputs.size() < 2) throw Error("average: give at least two images");
  std::vector<Image> images;
  bool eight_bit = true;
  for (const std::string& p : o.inputs) {
    ImageInfo info;
    images.push_back(read_image(p, &info));
    eight_bit = eight_bit && info.bits == 8;
  }
  write_output_image(o.output, average(images, eight_bit, o.inputs), eight_bit ? 8 : 16);
  std::fprintf(stderr, "wrinkle: averaged %zu images into %s (%s)\n", images.size(),
               o.output.c_str(), eight_bit ? "GL 8-bit arithmetic" : "exact");
  return 0;
}

}  // namespace average_command

Command add_average(CLI::App& app) {
  using namespace average_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("average",
                                     "Blend n equal-sized images, each weighted 1/n "
                                     "(CONSTANT_ALPHA, ONE; 8-bit PNGs use GL's 8-bit arithmetic)");
  sub->add_option("images", o->inputs, "input images (PNG or EXR), two or more")->required();
  sub->add_option("-o,--output", o->output, "output image (.png or .exr)")->required();
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
