#pragma once

// urdfdom's console_bridge messages, shared by the URDF model and geometry loaders: one
// process-wide handler, so that loads on several threads never see each other's handler.

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <atomic>
#include <mutex>
#include <string>

namespace cyclik::internal {

/// A console_bridge output handler that collects urdfdom's error messages while cyclik parses
/// (they become the hint of a cyclik::Error instead of being printed) and forwards everything
/// else to the handler that was active before. It is never destroyed, so console_bridge's
/// "previous handler" pointer never dangles.
class UrdfdomLog final : public console_bridge::OutputHandler {
 public:
  static UrdfdomLog& instance() {
    static UrdfdomLog* const log = new UrdfdomLog();
    return *log;
  }

  /// Called by console_bridge with its own lock held.
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    if (capturing_.load() && level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      std::lock_guard<std::mutex> lock(text_mutex_);
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    } else if (console_bridge::OutputHandler* forward = forward_.load()) {
      forward->log(text, level, filename, line);
    }
  }

  /// urdf::parseURDF(xml), its error messages into `messages`. Serialized: console_bridge's
  /// handler is process-wide.
  urdf::ModelInterfaceSharedPtr parse(const std::string& xml, std::string& messages) {
    std::lock_guard<std::mutex> lock(parse_mutex_);
    console_bridge::OutputHandler* const previous = console_bridge::getOutputHandler();
    if (previous != this) forward_ = previous;
    {
      std::lock_guard<std::mutex> text_lock(text_mutex_);
      text_.clear();
    }
    capturing_ = true;
    console_bridge::useOutputHandler(this);
    struct Restore {
      UrdfdomLog& log;
      console_bridge::OutputHandler* previous;
      ~Restore() {
        console_bridge::useOutputHandler(previous == &log ? log.forward_.load() : previous);
        log.capturing_ = false;
      }
    };
    urdf::ModelInterfaceSharedPtr model;
    {
      Restore restore{*this, previous};
      try {
        model = urdf::parseURDF(xml);
      } catch (...) {
        model.reset();  // urdfdom signals failure by null; nothing may escape a load
      }
    }
    std::lock_guard<std::mutex> text_lock(text_mutex_);
    messages = text_;
    return model;
  }

 private:
  UrdfdomLog() = default;

  std::mutex parse_mutex_;
  std::mutex text_mutex_;
  std::atomic<bool> capturing_{false};
  std::atomic<console_bridge::OutputHandler*> forward_{nullptr};
  std::string text_;
};

}  // namespace cyclik::internal
