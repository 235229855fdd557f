#include "freeflight/core/logger.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>

#include <memory>

#include "freeflight/core/error.hpp"

namespace freeflight::core {
namespace {

std::shared_ptr<spdlog::logger>& instance() {
  static std::shared_ptr<spdlog::logger> log = [] {
    auto l = std::make_shared<spdlog::logger>("freeflight", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    l->set_pattern("%v");
    l->set_level(spdlog::level::info);
    return l;
  }();
  return log;
}

int g_rank = 0;

}  // namespace

void init_logging(int rank, const std::string& level, bool quiet) {
  g_rank = rank;
  spdlog::level::level_enum lvl = spdlog::level::from_str(level);
  // from_str maps unknown names to "off": tell a typo from a real "off".
  if (lvl == spdlog::level::off && level != "off") {
    throw InputError("--log-level: unknown level '" + level + "' (use one of " + kLogLevels + ")");
  }
  if (quiet && lvl < spdlog::level::warn) lvl = spdlog::level::warn;
  auto log = std::make_shared<spdlog::logger>("freeflight", std::make_shared<spdlog::sinks::stdout_sink_mt>());
  if (rank == 0) {
    // Rank 0 speaks for the run; warnings and errors go to stdout with their level, in order.
    log->set_pattern("%^%L%$ %v");
    log->set_level(lvl);
  } else {
    // Other ranks say only what rank 0 cannot know: their own errors.
    log->set_pattern(fmt::format("E [rank {}] %v", rank));
    log->set_level(spdlog::level::err);
  }
  log->flush_on(spdlog::level::info);
  instance() = log;
}

void add_log_file(const std::string& path) {
  if (g_rank != 0) return;
  try {
    auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, false);
    sink->set_pattern("[%Y-%m-%d %H:%M:%S.%e] %L %v");
    sink->set_level(spdlog::level::debug);
    instance()->sinks().push_back(sink);
    if (instance()->level() > spdlog::level::debug) {
      // The file keeps debug detail even when the terminal is quiet: raise the logger, filter the terminal.
      const auto terminal_level = instance()->level();
      instance()->sinks().front()->set_level(terminal_level);
      instance()->set_level(spdlog::level::debug);
    }
  } catch (const spdlog::spdlog_ex& e) {
    throw IoError("cannot open the log file '" + path + "': " + e.what());
  }
}

spdlog::logger& logger() { return *instance(); }

}  // namespace freeflight::core
