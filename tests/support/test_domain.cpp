#include "test_domain.hpp"

#include <cstdlib>
#include <stdexcept>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace delta::testing {

int TestDomainId() {
  static const int kId = [] {
    for (int id = 1; id <= 100; ++id) {
      int fd = socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<uint16_t>(32768 + id));
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) return id;  // fd kept open: reserved
      close(fd);
    }
    throw std::runtime_error("no free DDS domain id in 1..100 for this test process");
  }();
  return kId;
}

runtime::DdsConfig TestDds() {
  return runtime::ResolveDdsConfig(TestDomainId(), "", "test-" + std::to_string(getpid()));
}

std::string BinDir() {
  const char* d = std::getenv("DELTA_BIN_DIR");
  return d ? d : DELTA_DEFAULT_BIN_DIR;
}

std::string SourceDir() {
  const char* d = std::getenv("DELTA_SOURCE_DIR");
  return d ? d : DELTA_DEFAULT_SOURCE_DIR;
}

}  // namespace delta::testing
