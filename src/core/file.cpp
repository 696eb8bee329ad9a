#include "wrinkle/core/file.hpp"

#include <fstream>

#include "detail/atomic_write.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::core {

void write_file(const std::string& path, std::string_view bytes) {
  detail::write_atomically<Error>(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot create (is the folder writable?)");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw Error(path + ": write failed (disk full?)");
  });
}

}  // namespace wrinkle::core
