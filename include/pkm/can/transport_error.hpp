#pragma once
/// \file transport_error.hpp
/// The error thrown when an OS transport cannot be opened (setup time only;
/// send/receive never throw). what() names the transport, the endpoint and
/// the OS reason, e.g. "SocketCAN can0: socket(PF_CAN, SOCK_RAW, CAN_RAW):
/// Address family not supported by protocol (this kernel has no CAN support)".

#include <stdexcept>
#include <string>

namespace pkm::can {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pkm::can
