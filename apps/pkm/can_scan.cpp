/// \file can_scan.cpp
/// `pkm can-scan --can URL`: the CANopen nodes on a bus that answer, one line
/// each (pkm::can::scan_bus, describe_node): NMT state from the heartbeats
/// seen, device type, identity, CiA 402 drive modes, device name. SDO reads
/// only; no NMT command, so the bus is left as it was.

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "pkm/can/bus_scan.hpp"
#include "pkm/can/socketcand_transport.hpp"
#include "pkm/can/transport_error.hpp"

namespace pkm::app {
namespace {

struct CanScanArgs {
  std::string can_url;
  std::string nodes{"1-127"};
  int timeout_ms{50};
  int listen_ms{300};
};

/// "FIRST-LAST" or "N", node ids 1..127 (UsageError otherwise).
void parse_node_range(const std::string& text, can::BusScanOptions& o) {
  const auto bad = [&text] {
    return UsageError("--nodes: expected FIRST-LAST or N with node ids 1..127, first ≤ last, got '" + text + "'");
  };
  const auto dash = text.find('-');
  const std::string first = text.substr(0, dash);
  const std::string last = dash == std::string::npos ? first : text.substr(dash + 1);
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 3 || s.find_first_not_of("0123456789") != std::string::npos) throw bad();
    return std::stoi(s);
  };
  const int a = number(first), b = number(last);
  if (a < 1 || b > 127 || a > b) throw bad();
  o.first_node = static_cast<std::uint8_t>(a);
  o.last_node = static_cast<std::uint8_t>(b);
}

int can_scan_command(const CanScanArgs& a) {
  can::BusScanOptions o;
  parse_node_range(a.nodes, o);
  if (a.timeout_ms < 1 || a.timeout_ms > 10'000) throw UsageError("--timeout-ms must be 1..10000");
  if (a.listen_ms < 0 || a.listen_ms > 60'000) throw UsageError("--listen-ms must be 0..60000");
  o.sdo_timeout_us = can::TimeUs{a.timeout_ms} * 1000;
  o.listen_us = can::TimeUs{a.listen_ms} * 1000;
  o.max_scan_us = o.listen_us + 10 * o.sdo_timeout_us + 1'000'000;

  std::unique_ptr<can::Transport> link;
  try {
    link = can::open_transport(a.can_url);
  } catch (const can::TransportError& e) {
    throw can::TransportError("--can " + a.can_url + ": " + e.what() +
                              " (is the bus there? e.g. `pkm drive-sim --listen 127.0.0.1:PORT` for socketcand)");
  }
  const std::string range = std::to_string(o.first_node) + "-" + std::to_string(o.last_node);
  const bool show_progress = ::isatty(STDERR_FILENO) == 1;
  if (show_progress) {
    o.progress = [&range](double fraction) {
      std::fprintf(stderr, "\rscanning nodes %s: %3d %%", range.c_str(), static_cast<int>(fraction * 100));
      std::fflush(stderr);
    };
  }
  const can::TimeUs t0 = can::monotonic_us();
  const std::vector<can::ScannedNode> nodes = can::scan_bus(*link, o);
  const double seconds = static_cast<double>(can::monotonic_us() - t0) * 1e-6;
  if (show_progress) std::fprintf(stderr, "\r%40s\r", "");
  for (const can::ScannedNode& n : nodes) std::printf("%s\n", can::describe_node(n).c_str());
  std::fflush(stdout);
  if (nodes.empty()) {
    std::fprintf(stderr,
                 "pkm can-scan: no node answered on %s (ids %s, SDO timeout %d ms, %.2f s): check the link, "
                 "the bitrate and the node ids\n",
                 a.can_url.c_str(), range.c_str(), a.timeout_ms, seconds);
    return kExitRowsFailed;
  }
  std::fprintf(stderr, "pkm can-scan: %zu node%s answered on %s (ids %s, %.2f s)\n", nodes.size(),
               nodes.size() == 1 ? "" : "s", a.can_url.c_str(), range.c_str(), seconds);
  return kExitOk;
}

}  // namespace

Command add_can_scan_command(CLI::App& pkm) {
  auto args = std::make_shared<CanScanArgs>();
  CLI::App* app = pkm.add_subcommand(
      "can-scan", "list the CANopen nodes that answer on a CAN link: NMT state, device type, identity, drive modes, name");
  app->add_option("--can", args->can_url,
                  "CAN link: socketcand://HOST:PORT[/CHANNEL] (e.g. pkm drive-sim) or socketcan://IFACE")
      ->required();
  app->add_option("--nodes", args->nodes, "node ids to probe, FIRST-LAST or N (1..127)")->capture_default_str();
  app->add_option("--timeout-ms", args->timeout_ms, "SDO timeout per request, ms (all ids are probed at once)")
      ->capture_default_str();
  app->add_option("--listen-ms", args->listen_ms, "listen for heartbeats at least this long, ms")
      ->capture_default_str();
  app->footer(
      "One line per answering node on stdout, beginning 'node N'; a summary on stderr. Reads (SDO uploads of\n"
      "0x1000, 0x1018, 0x6502, 0x1008) only: no NMT command, no write (docs/canopen.md, pkm can-scan).\n"
      "Exit codes: 0 at least one node answered, 1 none answered, 2 usage error or the link cannot be opened.");
  return {app, [args] { return can_scan_command(*args); }};
}

}  // namespace pkm::app
