// 10 — Translucent polygons. Three colored squares at different depths, handed to the renderer
// nearest first. Left: sorted back to front (the renderer's default) with "over" blending
// (SRC_ALPHA, ONE_MINUS_SRC_ALPHA); middle: the same unsorted — where squares overlap, the far
// one is blended over the near one, wrongly; right: additive blending (SRC_ALPHA, ONE), which
// commutes, so order does not matter. 4x MSAA into an sRGB framebuffer, blended in linear.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  const Vec3 colors[3] = {{0.9, 0.15, 0.1}, {0.1, 0.8, 0.2}, {0.15, 0.3, 0.95}};
  const Vec3 offsets[3] = {
      {-0.75, -0.55, 0.4}, {-0.35, -0.2, 0.0}, {-0.05, -0.65, -0.4}};  // nearest first
  for (int k = 0; k < 3; ++k) {
    RenderObject q = quad(translate(offsets[k]) * scale(0.9), colors[k]);
    q.material.opacity = 0.55;
    w.objects.push_back(q);
  }
  RenderObject floor = quad(translate(Vec3(-2, -2, -1)) * scale(4), Vec3(0.9, 0.9, 0.85));
  SolidParams checker;
  checker.kind = SolidKind::checker;
  floor.material.solid = make_solid_field(checker);
  w.objects.push_back(floor);
  const Mat4 view = translate(Vec3(0, 0, -3)) * rotate(0, -20), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.ambient = 1;
  s.cull_back = false;
  const Image sorted = render(w, view, proj, s);
  s.sort_translucent = false;
  const Image unsorted = render(w, view, proj, s);
  BlendState add;
  add.src_rgb = add.src_alpha = BlendFactor::src_alpha;
  add.dst_rgb = add.dst_alpha = BlendFactor::one;
  for (int k = 0; k < 3; ++k) w.objects[static_cast<std::size_t>(k)].material.blend = add;
  const Image additive = render(w, view, proj, s);
  s.sort_translucent = true;
  const Image additive_sorted = render(w, view, proj, s);
  // Where do the squares overlap? Render each alone, opaque, and count coverage.
  std::vector<int> cover(static_cast<std::size_t>(a.size * a.size), 0);
  for (int k = 0; k < 3; ++k) {
    World one;
    one.objects = {quad(translate(offsets[k]) * scale(0.9), Vec3(1, 1, 1))};
    RenderSettings so = s;
    so.clear = Vec4(0, 0, 0, 0);
    const Image m = render(one, view, proj, so);
    for (int y = 0; y < a.size; ++y)
      for (int x = 0; x < a.size; ++x)
        cover[static_cast<std::size_t>(y * a.size + x)] += m.at(x, y, 3) > 0;  // any sample
  }
  int overlap = 0, differ_in = 0, differ_out = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      bool differ = false;
      for (int k = 0; k < 3; ++k) differ |= sorted.at(x, y, k) != unsorted.at(x, y, k);
      const bool ov = cover[static_cast<std::size_t>(y * a.size + x)] >= 2;
      overlap += ov;
      (ov ? differ_in : differ_out) += differ;
    }
  Checks check;
  check(overlap > a.size * a.size / 50,
        std::to_string(overlap) + " pixels lie under two or more squares");
  check(differ_out == 0,
        "sorted and unsorted differ nowhere else (" + std::to_string(differ_out) + " pixels)");
  check(differ_in > overlap / 2,
        "and they differ where squares overlap (" + std::to_string(differ_in) + " pixels)");
  check(max_abs_difference(additive, additive_sorted) <= 1.0 / 255 + 1e-6,
        "additive blending does not depend on the order (to one 8-bit step)");
  save(a, "10_translucency", hstack({sorted, unsorted, additive}),
       "Translucent polygons: sorted, unsorted, additive",
       "Three squares of opacity 0.55 given nearest first. Left: sorted back to front, SRC_ALPHA / "
       "ONE_MINUS_SRC_ALPHA. "
       "Middle: unsorted - wrong only where they overlap. Right: SRC_ALPHA / ONE, "
       "order-independent. 4x MSAA into an sRGB framebuffer: blended per sample in linear, "
       "encoded by GL's formula.",
       {{"overlap pixels", std::to_string(overlap)},
        {"sorted != unsorted there", std::to_string(differ_in)},
        {"sorted != unsorted elsewhere", std::to_string(differ_out)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "10_translucency: error: %s\n", e.what());
  return 1;
}
