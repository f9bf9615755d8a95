#pragma once
// A recording mapped read-only into memory: the reader walks its records in place. An hour of a
// robot's topics is gigabytes (door_open's 63 s: 42 MB); read into a buffer it was held twice,
// and a replay decoded a third copy before publishing the first sample.
#include <cstdint>
#include <span>
#include <string>

namespace delta::recording {

class McapFile {
 public:
  // McapError naming the path and the reason when it cannot be opened or mapped.
  explicit McapFile(std::string path);
  ~McapFile();
  McapFile(const McapFile&) = delete;
  McapFile& operator=(const McapFile&) = delete;

  std::span<const uint8_t> bytes() const { return {data_, size_}; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace delta::recording
