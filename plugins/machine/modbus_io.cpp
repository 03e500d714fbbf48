// SPDX-License-Identifier: Apache-2.0
#include "modbus_io.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <utility>

#include <modbus.h>

namespace cellnet::machine {
namespace {

const char* table_word(ModbusPoint::Table table) {
  switch (table) {
    case ModbusPoint::Table::COIL: return "coil";
    case ModbusPoint::Table::DISCRETE_INPUT: return "input";
    case ModbusPoint::Table::HOLDING_REGISTER: return "holding";
    case ModbusPoint::Table::INPUT_REGISTER: return "register";
  }
  return "coil";
}

std::vector<std::string> names_in(const std::map<std::string, ModbusPoint>& points, ModbusPoint::Table table) {
  std::vector<std::string> out;
  for (const auto& [name, point] : points) {
    if (point.table == table) out.push_back(name);
  }
  return out;
}

/// Seconds as libmodbus's (seconds, microseconds).
void set_timeouts(modbus_t* context, double seconds) {
  const auto whole = static_cast<std::uint32_t>(seconds);
  const auto micro = static_cast<std::uint32_t>(std::lround((seconds - whole) * 1e6));
  modbus_set_response_timeout(context, whole, std::min<std::uint32_t>(micro, 999999));
}

}  // namespace

std::optional<ModbusPoint> parse_modbus_point(const std::string& text, std::string& error) {
  const auto space = text.find(' ');
  const std::string word = text.substr(0, space);
  ModbusPoint point;
  if (word == "coil") {
    point.table = ModbusPoint::Table::COIL;
  } else if (word == "input") {
    point.table = ModbusPoint::Table::DISCRETE_INPUT;
  } else if (word == "holding") {
    point.table = ModbusPoint::Table::HOLDING_REGISTER;
  } else if (word == "register") {
    point.table = ModbusPoint::Table::INPUT_REGISTER;
  } else {
    error = "'" + text + "' must be `coil N` (an output), `input N` (a discrete input), `holding N` or `register N` "
            "(a holding or input register, sampled)";
    return std::nullopt;
  }
  const std::string number = space == std::string::npos ? "" : text.substr(text.find_first_not_of(' ', space));
  char* end = nullptr;
  errno = 0;
  const long address = number.empty() ? -1 : std::strtol(number.c_str(), &end, 10);
  if (number.empty() || end != number.c_str() + number.size() || errno == ERANGE || address < 0 || address > 65535) {
    error = "'" + text + "': the address must be a whole number from 0 to 65535 (the protocol's 0-based address)";
    return std::nullopt;
  }
  point.address = static_cast<int>(address);
  return point;
}

ModbusIo::ModbusIo(ModbusLink link, std::map<std::string, ModbusPoint> points)
    : link_(std::move(link)), points_(std::move(points)) {
  state_.error = "not connected yet";
}

ModbusIo::~ModbusIo() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ModbusIo::start() {
  thread_ = std::thread([this] { run(); });
  std::unique_lock lock(mutex_);
  // Bounded: an attempt ends within the connect timeout, and the first reads within one response timeout each.
  const auto limit = std::chrono::duration<double>(2 * link_.timeout_s * static_cast<double>(points_.size() + 1) + 1);
  attempted_.wait_for(lock, limit, [this] { return first_attempt_done_; });
}

std::vector<std::string> ModbusIo::inputs() const { return names_in(points_, ModbusPoint::Table::DISCRETE_INPUT); }

std::vector<std::string> ModbusIo::outputs() const { return names_in(points_, ModbusPoint::Table::COIL); }

bool ModbusIo::set_output(const std::string& name, bool value) {
  const auto it = points_.find(name);
  if (it == points_.end() || it->second.table != ModbusPoint::Table::COIL) return false;
  {
    std::lock_guard lock(mutex_);
    writes_.push_back({name, it->second.address, value});
    ++writes_queued_;
  }
  wake_.notify_all();
  return true;
}

std::optional<bool> ModbusIo::input(const std::string& name) const {
  const auto it = points_.find(name);
  if (it == points_.end() || it->second.table != ModbusPoint::Table::DISCRETE_INPUT) return std::nullopt;
  std::lock_guard lock(mutex_);
  const auto bit = bits_.find(name);
  return bit != bits_.end() && bit->second;
}

bool ModbusIo::settled() const {
  std::lock_guard lock(mutex_);
  return writes_seen_ >= writes_queued_;
}

LinkState ModbusIo::link() const {
  std::lock_guard lock(mutex_);
  return state_;
}

std::map<std::string, double> ModbusIo::registers() const {
  std::lock_guard lock(mutex_);
  return registers_;
}

std::string ModbusIo::where() const { return link_.host + ":" + std::to_string(link_.port); }

void ModbusIo::run() {
  // The protocol-independent constructor resolves a host name (`plc-lathe.local`) as well as an address.
  modbus_t* context = modbus_new_tcp_pi(link_.host.c_str(), std::to_string(link_.port).c_str());
  if (context == nullptr) {
    fault("Modbus " + where() + ": " + modbus_strerror(errno));
    std::lock_guard lock(mutex_);
    first_attempt_done_ = true;
    attempted_.notify_all();
    return;
  }
  modbus_set_slave(context, link_.unit);
  set_timeouts(context, link_.timeout_s);
  bool connected = false;
  double backoff = link_.backoff_s;
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) break;
    }
    std::string error;
    bool broken = true;
    bool ok = false;
    if (!connected) {
      connected = modbus_connect(context) == 0;
      if (!connected) {
        error = "Modbus " + where() + ": " + modbus_strerror(errno);
      } else {
        std::lock_guard lock(mutex_);
        drop_writes();
      }
    }
    if (connected) {
      ok = cycle(context, error, broken);
      if (!ok && broken) {
        modbus_close(context);
        connected = false;
      }
    }
    if (ok) {
      backoff = link_.backoff_s;
      std::lock_guard lock(mutex_);
      state_.up = true;
    } else {
      fault(error);
    }
    {
      std::lock_guard lock(mutex_);
      if (!first_attempt_done_) {
        first_attempt_done_ = true;
        attempted_.notify_all();
      }
    }
    if (ok) {
      wait(link_.poll_s);
    } else {
      wait(backoff);
      backoff = std::min(2 * backoff, link_.backoff_max_s);
    }
  }
  if (connected) modbus_close(context);
  modbus_free(context);
}

bool ModbusIo::cycle(void* opaque, std::string& error, bool& broken) {
  auto* context = static_cast<modbus_t*>(opaque);
  auto failed = [&](const std::string& what, const std::string& name, const ModbusPoint& point) {
    const int code = errno;
    // An exception response comes from a server that is there: the connection stays.
    broken = !(code > MODBUS_ENOBASE && code <= MODBUS_ENOBASE + MODBUS_EXCEPTION_GATEWAY_TARGET);
    error = "Modbus " + where() + ": " + what + " " + table_word(point.table) + " " + std::to_string(point.address) +
            " (" + name + "): " + modbus_strerror(code);
    return false;
  };
  std::deque<Write> writes;
  std::uint64_t queued = 0;
  {
    std::lock_guard lock(mutex_);
    writes.swap(writes_);
    queued = writes_queued_;
  }
  for (const auto& w : writes) {
    if (modbus_write_bit(context, w.address, w.value ? 1 : 0) != 1) {
      const bool result = failed("writing", w.name, points_.at(w.name));
      // The writes after the failed one are dropped with it: the command that queued them fails.
      std::lock_guard lock(mutex_);
      writes_seen_ = queued;
      return result;
    }
  }
  std::map<std::string, bool> bits;
  std::map<std::string, double> registers;
  for (const auto& [name, point] : points_) {
    std::uint8_t bit = 0;
    std::uint16_t word = 0;
    int rc = 1;
    switch (point.table) {
      case ModbusPoint::Table::COIL: continue;
      case ModbusPoint::Table::DISCRETE_INPUT: rc = modbus_read_input_bits(context, point.address, 1, &bit); break;
      case ModbusPoint::Table::HOLDING_REGISTER: rc = modbus_read_registers(context, point.address, 1, &word); break;
      case ModbusPoint::Table::INPUT_REGISTER: rc = modbus_read_input_registers(context, point.address, 1, &word); break;
    }
    if (rc != 1) {
      std::lock_guard lock(mutex_);
      writes_seen_ = queued;
      return failed("reading", name, point);
    }
    if (point.table == ModbusPoint::Table::DISCRETE_INPUT) {
      bits[name] = bit != 0;
    } else {
      registers[name] = word;
    }
  }
  std::lock_guard lock(mutex_);
  bits_ = std::move(bits);
  registers_ = std::move(registers);
  writes_seen_ = queued;
  return true;
}

void ModbusIo::fault(const std::string& error) {
  std::lock_guard lock(mutex_);
  // Counted once per outage: the device fails the command that was running when the link went, and refuses
  // new ones while it stays down.
  if (state_.up || state_.faults == 0) ++state_.faults;
  state_.up = false;
  state_.error = error;
  drop_writes();
}

void ModbusIo::drop_writes() {
  // Outputs are never written late: a write that waited out an outage would move the machine on reconnect,
  // for a command that has failed meanwhile.
  writes_.clear();
  writes_seen_ = writes_queued_;
}

void ModbusIo::wait(double seconds) {
  std::unique_lock lock(mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return stopping_ || !writes_.empty(); });
}

}  // namespace cellnet::machine
