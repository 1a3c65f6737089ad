#pragma once
// `--allow-commands`: the page's OBC commands (mode request, NMT to the ADCS), sent one at a time on a
// worker thread through bench/obc_client (the code of adcs-obc) on a bus of their own, so the listener's
// bus stays receive-only. Each command and its result is logged on stderr and kept for the page.
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "adcs/bench/obc_client.hpp"
#include "adcs/bench/watch/command_handler.hpp"

namespace adcs::bench::watch {

struct SentCommand {
  std::int64_t t_ns = 0;
  std::string command;  // "mode nominal", "nmt start"
  bool ok = false;
  std::string result;
};

class CommandSender final : public CommandHandler {
 public:
  static tl::expected<std::unique_ptr<CommandSender>, std::string> open(const std::string& busUri, double timeout_s);
  ~CommandSender() override;
  // {"command": "mode", "value": "nominal"} | {"command": "nmt", "value": "start"}
  void submit(const nlohmann::json& request, std::function<void(int, nlohmann::json)> done) override;
  std::vector<SentCommand> sent() const;

 private:
  explicit CommandSender(std::unique_ptr<ObcClient> client);
  void work();
  struct Job {
    std::string command, value;
    std::function<void(int, nlohmann::json)> done;
  };
  std::unique_ptr<ObcClient> client_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> jobs_;
  std::vector<SentCommand> sent_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace adcs::bench::watch
