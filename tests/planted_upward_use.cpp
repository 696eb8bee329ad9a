// Not part of any program: an object file for layers_check_catches_upward_link, which adds it
// to a copy of the surface layer's library. It uses the texture layer (an upward use), so the
// link check must fail on that copy and name this object and wrinkle::texture::Image.
#include "wrinkle/texture/image.hpp"

int planted_upward_use() { return wrinkle::Image(1, 1, 1).width(); }
