#include <cstdio>
#include <wrinkle/wrinkle.hpp>

int main() {
  auto torus = wrinkle::make_surface(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  auto bump = wrinkle::make_displacement(R"({"type":"waves","amplitude":0.02,"fu":8,"fv":4})");
  wrinkle::Vec3 exact = wrinkle::displaced_normal(*torus, *bump, 0.3, 0.7, wrinkle::NormalMethod::exact);
  wrinkle::Vec3 blinn = wrinkle::displaced_normal(*torus, *bump, 0.3, 0.7, wrinkle::NormalMethod::first_order);
  std::printf("error %.3g rad, bound %.3g rad\n", wrinkle::angle_between(exact, blinn),
              wrinkle::first_order_error_bound(*torus, *bump, 0.3, 0.7));
}
