#include "adcs/bench/watch/watch_tool.hpp"

#include <memory>

#include "adcs/bench/watch/watch_run.hpp"
#include "adcs/paths/data_dir.hpp"

namespace adcs::bench::watch {

WatchCommand addWatchCommand(CLI::App& app) {
  auto o = std::make_shared<WatchOptions>();
  o->webDir = paths::dataFile("bench/watch/web").string();  // the data tree (installed or the build's links)
  auto* sub = app.add_subcommand("watch", "live view of the bus and the spacecraft in the browser: a passive listener "
                                          "(never sends on the bus) serving a page, a JSON endpoint and a WebSocket");
  sub->add_option("--bus", o->bus, "live bus: socketcan:IFACE (vcan0, can0, ...) or udp:PORT");
  sub->add_option("--replay", o->replay, "replay a recorded bus.log (candump -L) instead of a live bus");
  sub->add_option("--speed", o->speed, "replay pace: K times the recorded speed (0: as fast as it reads)")->capture_default_str();
  sub->add_flag("--exit-at-end", o->exitAtEnd, "replay: exit once the whole log has been shown");
  sub->add_option("--http", o->http, "HOST:PORT to serve on (127.0.0.1 by default; another address is warned about; "
                                     "port 0 picks a free one)")->capture_default_str();
  sub->add_option("--truth", o->truth, "the plant's truth.csv: truth attitude and pointing/knowledge error");
  sub->add_option("--frame", o->frame, "orbit frame of the nadir profile for the pointing error: jnanam or pegasus")
      ->capture_default_str();
  sub->add_option("--bitrate", o->bitrate_bps, "bit rate for the bus load [bit/s]")->capture_default_str();
  sub->add_option("--heartbeat-timeout", o->heartbeatTimeout_s, "a node is alive with a heartbeat this recent [s]")
      ->capture_default_str();
  sub->add_option("--history", o->history, "chart rows kept per series (whole run, evenly thinned)")->capture_default_str();
  sub->add_option("--rate", o->publish_Hz, "page updates per second")->capture_default_str();
  sub->add_flag("--allow-commands", o->allowCommands, "let the page send OBC commands (ADCS mode request, NMT) through "
                                                      "adcs-obc's SDO/NMT code; each one is logged");
  sub->add_option("--command-timeout", o->commandTimeout_s, "SDO answer timeout of a page command [s]")->capture_default_str();
  sub->add_option("--web-dir", o->webDir, "the page's files")->capture_default_str();
  sub->add_option("--lib-dir", o->libDir, "dygraphs (Debian libjs-dygraphs)")->capture_default_str();
  sub->add_option("--ready-file", o->readyFile, "write the page's URL to this file once listening (scripts, run --watch)");
  sub->add_option("--rcvbuf", o->receiveBuffer_B, "socket receive buffer to ask for [bytes] (capped by net.core.rmem_max)")
      ->capture_default_str();
  sub->add_flag("--quiet", o->quiet, "no status lines");
  return WatchCommand{sub, [o] { return runWatch(*o); }};
}

}  // namespace adcs::bench::watch
