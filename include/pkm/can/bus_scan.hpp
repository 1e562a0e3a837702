#pragma once
/// \file bus_scan.hpp
/// Which CANopen nodes are on a bus, and what they are (setup time: blocks,
/// allocates and throws; pkm::can; `pkm can-scan`).
///
/// scan_bus() probes every node id of a range at once: one SdoClient per id,
/// each on its own default SDO channel (request 0x600 + id, response 0x580 +
/// id, CiA 301 §7.3.5 pre-defined connection set), so 127 ids take about one
/// SDO timeout, not 127. Each probe reads 0x1000 (device type) first; only a
/// node that answered it (with a value or with an abort: an abort is an
/// answer) is asked for the rest, one object at a time: 0x1018:1–4 (identity;
/// 1018:1 missing skips 2–4), 0x6502 (CiA 402 supported drive modes) and
/// 0x1008 (manufacturer device name, segmented upload). Meanwhile it records
/// the heartbeat and boot-up frames (0x700 + id) it sees, for at least
/// `listen_us`. A node that only sends heartbeats is listed too (its SDO reads
/// timed out).
///
/// It sends SDO requests (and, after a timeout, the SDO abort CiA 301
/// prescribes) and nothing else: no NMT command, no write, so a scan leaves
/// the bus as it found it.
///
/// Between passes it calls link.wait_readable(1): on an OS link that blocks
/// ≤ 1 ms for the next frame; a test link serves its simulated drives there
/// (test/can/bus_scan_test.cpp), as AnsweringLink does for the lock-step paths.
/// Bounded: ≤ max(listen_us, 7 SDO timeouts per answering node plus the
/// transfers' own time), and never more than `max_scan_us`.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pkm/can/clock.hpp"
#include "pkm/can/frame.hpp"
#include "pkm/can/transport.hpp"

namespace pkm::can {

/// What one node told the scan. An object that is not there has no value and
/// the abort code its read ended with (0 while it was never read).
struct ScannedNode {
  std::uint8_t node_id{0};
  std::uint8_t nmt_state{0xFF};  ///< last heartbeat byte (0x00 boot-up, 0x04, 0x05, 0x7F); 0xFF none seen
  bool boot_up_seen{false};      ///< a boot-up frame (heartbeat byte 0x00) came during the scan
  std::optional<std::uint32_t> device_type;            ///< 0x1000
  std::array<std::optional<std::uint32_t>, 4> identity;  ///< 0x1018:1–4 vendor, product, revision, serial
  std::optional<std::uint32_t> supported_modes;        ///< 0x6502 (CiA 402)
  std::string device_name;                             ///< 0x1008, trailing NULs removed ("" when absent)
  bool has_device_name{false};
  std::uint32_t first_abort_code{0};  ///< the first read of this node that failed (0: none)
  std::uint32_t device_type_abort{0};
  std::array<std::uint32_t, 4> identity_abort{};
  std::uint32_t modes_abort{0};
  std::uint32_t name_abort{0};

  /// The node answered an SDO read (0x1000 with a value or an abort), not only heartbeats.
  bool answered_sdo() const;
};

struct BusScanOptions {
  std::uint8_t first_node{1}, last_node{127};  ///< node ids probed, 1..127, first ≤ last
  TimeUs sdo_timeout_us{50'000};  ///< per SDO request (SdoClient timeout)
  TimeUs listen_us{300'000};      ///< heartbeat listening window: the scan lasts at least this long
  TimeUs max_scan_us{5'000'000};  ///< hard bound: transfers still running then count as timed out
  ClockUs clock{&monotonic_us};
  /// Called from the scan loop when the done fraction (0..1) grows by ≥ 1 %, and with 1 at the end.
  std::function<void(double fraction)> progress;
};

/// A link that fails under the scan (bus-off, closed, an OS error while sending).
class BusScanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Scans `options.first_node`..`last_node` (see the file comment); the nodes
/// that answered, ascending by id. Throws std::invalid_argument for a bad
/// range and BusScanError when a request cannot be sent (a full TX queue is
/// retried, not an error).
std::vector<ScannedNode> scan_bus(Transport& link, const BusScanOptions& options = {});

/// One line, "node 1: NMT pre-operational, device type 0x00020192 (CiA 402
/// drive, servo), vendor 0x504B4D00 product 0x53494D31 revision 0x00010000
/// serial 0x00000001, modes cst, name 'pkm simulated CiA 402 drive'"; a
/// missing object reads e.g. "modes 0x6502 missing (object does not exist in
/// the object dictionary)".
std::string describe_node(const ScannedNode& node);

/// 0x1000 decoded: "CiA 402 drive, servo", "CiA 401 device, additional information 0x0002", …
std::string describe_device_type(std::uint32_t device_type_1000);

/// 0x6502 decoded with the CiA 402 mode names, cyclic synchronous modes first
/// (csp csv cst), then the rest in bit order (pp vl pv tq hm ip cstca),
/// reserved bits as "bitN", manufacturer-specific bits 16–31 as one
/// "vendor 0xXXXX0000": 0x3A0 → "csp csv cst hm"; 0 → "none".
std::string describe_drive_modes(std::uint32_t modes_6502);

/// NMT state of a heartbeat byte: "pre-operational", "operational", "stopped", "boot-up".
std::string describe_nmt_state(std::uint8_t heartbeat_state);

}  // namespace pkm::can
