#pragma once
// What the server calls for POST /api/command (only with --allow-commands). The handler runs the
// command off the server thread and calls `done` exactly once, from any thread.
#include <functional>

#include <nlohmann/json.hpp>

namespace adcs::bench::watch {

class CommandHandler {
 public:
  virtual ~CommandHandler() = default;
  // done(httpStatus, reply)
  virtual void submit(const nlohmann::json& request, std::function<void(int, nlohmann::json)> done) = 0;
};

}  // namespace adcs::bench::watch
