// SPDX-License-Identifier: Apache-2.0
// The cell's log through an asynchronous spdlog logger with a writer thread of its own.
#include "supervisor/cell_log.hpp"

#include <spdlog/async_logger.h>
#include <spdlog/details/null_mutex.h>
#include <spdlog/details/thread_pool.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/systemd_sink.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <thread>

#include "supervisor/journal_stream.hpp"

namespace cellnet::runtime::detail {
namespace {

// Lines waiting for the writer: a few seconds of the busiest log (a command line per firing) at thousands of
// firings a second; past it the oldest are dropped rather than the engine held.
constexpr std::size_t QUEUE_LINES = 16384;

spdlog::level::level_enum to_spdlog(LogLevel level) {
  switch (level) {
    case LogLevel::TRACE:
      return spdlog::level::trace;
    case LogLevel::DEBUG:
      return spdlog::level::debug;
    case LogLevel::INFO:
      return spdlog::level::info;
    case LogLevel::WARN:
      return spdlog::level::warn;
    case LogLevel::ERROR:
      return spdlog::level::err;
  }
  return spdlog::level::info;
}

}  // namespace

/// Writes each line to the log's stream and flushes it (an operator tails the log, and a SIGKILL leaves every
/// line written so far), counting what it wrote; with no stream it only counts (the journal sink before it
/// wrote the line). Only the writer thread calls it.
class CellLog::CountingSink final : public spdlog::sinks::base_sink<spdlog::details::null_mutex> {
 public:
  explicit CountingSink(std::ostream* out) : out_(out) {}
  [[nodiscard]] std::uint64_t written() const { return written_.load(std::memory_order_acquire); }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (out_ != nullptr) {
      out_->write(msg.payload.data(), static_cast<std::streamsize>(msg.payload.size()));
      out_->put('\n');
      out_->flush();
    }
    written_.fetch_add(1, std::memory_order_release);
  }
  void flush_() override {
    if (out_ != nullptr) out_->flush();
  }

 private:
  std::ostream* out_;
  std::atomic<std::uint64_t> written_{0};
};

CellLog::Line::Line(const CellLog& log, LogLevel level, bool stamped)
    : log_(log), level_(level), shown_(!stamped || log.shows(level)) {
  if (shown_ && stamped) text_ << log.stamp();
}

CellLog::Line::~Line() {
  if (!shown_) return;
  std::string text = std::move(text_).str();
  if (!text.empty() && text.back() == '\n') text.pop_back();  // the sink ends every message with one
  log_.submit(level_, text);
}

CellLog::CellLog(std::ostream& out, const CellClock& clock, LogLevel level, std::string label)
    : clock_(clock),
      level_(level),
      label_(std::move(label)),
      writer_(std::make_shared<spdlog::details::thread_pool>(QUEUE_LINES, 1)) {
  // Under systemd, stdout is the journal's stream: the lines go to the journal natively, each with its level.
  const bool to_journal =
      out.rdbuf() == std::cout.rdbuf() && is_journal_stream(STDOUT_FILENO, std::getenv("JOURNAL_STREAM"));
  sink_ = std::make_shared<CountingSink>(to_journal ? nullptr : &out);
  std::vector<spdlog::sink_ptr> sinks;
  if (to_journal) sinks.push_back(std::make_shared<spdlog::sinks::systemd_sink_st>("cellnet"));
  sinks.push_back(sink_);
  logger_ = std::make_shared<spdlog::async_logger>("cell", sinks.begin(), sinks.end(), writer_,
                                                   spdlog::async_overflow_policy::overrun_oldest);
  logger_->set_level(spdlog::level::trace);  // the levels are filtered by Line, before a line is built
}

CellLog::~CellLog() {
  logger_.reset();
  writer_.reset();  // the pool's destructor writes what is queued and joins its thread
}

std::string CellLog::stamp() const {
  std::ostringstream text;  // a stream of its own, so no caller's formatting flags change
  text << std::fixed << std::setprecision(3) << std::setw(9) << clock_.now() << "  ";
  if (!label_.empty()) text << "[" << label_ << "] ";  // the controllers share one log
  return text.str();
}

void CellLog::submit(LogLevel level, std::string_view text) const {
  submitted_.fetch_add(1, std::memory_order_relaxed);
  logger_->log(to_spdlog(level), text);
}

void CellLog::wait_written() const {
  const std::uint64_t wanted = submitted_.load(std::memory_order_relaxed);
  while (sink_->written() + dropped() < wanted) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

std::uint64_t CellLog::dropped() const {
  return writer_->overrun_counter();
}

}  // namespace cellnet::runtime::detail
