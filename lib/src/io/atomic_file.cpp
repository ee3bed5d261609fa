#include "io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace morphpack {

Status WriteFileAtomically(const std::string& path, const std::string& data) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    return Status::Error(StatusCode::kIoError,
                         tmp + ": cannot open for writing: " + std::strerror(errno));
  }
  size_t n = std::fwrite(data.data(), 1, data.size(), f);
  int err = errno;
  bool ok = n == data.size();
  if (std::fflush(f) != 0) {
    ok = false;
    err = errno;
  }
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    err = errno;
  }
  if (!ok) {
    std::remove(tmp.c_str());
    return Status::Error(StatusCode::kIoError, tmp + ": write error: " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    std::remove(tmp.c_str());
    return Status::Error(StatusCode::kIoError,
                         "cannot rename " + tmp + " to " + path + ": " + std::strerror(err));
  }
  return Status::Ok();
}

}  // namespace morphpack
