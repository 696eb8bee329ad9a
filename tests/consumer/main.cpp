#include <cstdio>

#include <wrinkle/wrinkle.hpp>

int main() {
  const wrinkle::Sphere sphere(1.0);
  const wrinkle::Waves waves(0.01, 4, 4);
  const wrinkle::Vec3 n =
      wrinkle::displaced_normal(sphere, waves, 0.3, 0.4, wrinkle::NormalMethod::exact);
  const auto s = wrinkle::make_surface(R"({"type":"torus","major_radius":1,"minor_radius":0.25})");
  std::printf("%.17g %.17g %.17g %s\n", n.x(), n.y(), n.z(), s->type().c_str());
  return (n.norm() > 0.999999 && s->type() == "torus") ? 0 : 1;
}
