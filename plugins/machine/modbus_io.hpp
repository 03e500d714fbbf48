// SPDX-License-Identifier: Apache-2.0
#pragma once
// The machine device's Modbus TCP backend (libmodbus): the cell file maps each I/O name to a coil, a discrete
// input or a register of the machine's controller (a PLC, a machine tool's interface). A thread of its own
// talks to the server, so the device's cyclic step never waits on the network: it writes the outputs the
// commands set, in order, then reads every mapped input and register once per poll period into an image that
// the device reads. A lost connection is retried with a growing back-off; an exception response or a lost
// connection is a fault the device fails its running command with.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "digital_io.hpp"

namespace cellnet::machine {

/// Where one I/O name lives on the Modbus server (the protocol's 0-based address in its table).
struct ModbusPoint {
  enum class Table { COIL, DISCRETE_INPUT, HOLDING_REGISTER, INPUT_REGISTER } table = Table::COIL;
  int address = 0;
};

/// Reads a mapping `coil N`, `input N`, `holding N` or `register N` (N from 0 to 65535); nullopt with `error`.
std::optional<ModbusPoint> parse_modbus_point(const std::string& text, std::string& error);

/// The server and how to talk to it.
struct ModbusLink {
  std::string host = "127.0.0.1";
  int port = 502;
  int unit = 1;              ///< the unit (slave) id a request carries
  double poll_s = 0.05;      ///< period of reading the inputs and registers (wall seconds)
  double timeout_s = 0.5;    ///< connect and response timeout
  double backoff_s = 0.1;    ///< first wait before reconnecting; doubles after each failed attempt
  double backoff_max_s = 5;  ///< longest wait between attempts
};

/// The link's health as the device sees it.
struct LinkState {
  bool up = false;           ///< the last poll cycle succeeded
  std::uint64_t faults = 0;  ///< how many times the link went from up (or never tried) to down
  std::string error;         ///< the Modbus error text of the last fault
};

/// A DigitalIo over Modbus TCP: coils are outputs, discrete inputs are inputs, registers are samples.
/// @note set_output, input, settled, link and registers are called by the device's thread; the poll thread
/// is the only one that uses the libmodbus context.
class ModbusIo final : public DigitalIo {
 public:
  ModbusIo(ModbusLink link, std::map<std::string, ModbusPoint> points);
  ~ModbusIo() override;
  ModbusIo(const ModbusIo&) = delete;
  ModbusIo& operator=(const ModbusIo&) = delete;

  /// Starts the poll thread and waits (at most about two timeouts) for its first connection attempt.
  void start();
  [[nodiscard]] std::vector<std::string> inputs() const override;
  [[nodiscard]] std::vector<std::string> outputs() const override;
  /// Queues the write; the poll thread sends it at once. False when `name` is not a mapped coil.
  bool set_output(const std::string& name, bool value) override;
  [[nodiscard]] std::optional<bool> input(const std::string& name) const override;
  void step(double /*now*/) override {}
  [[nodiscard]] bool settled() const override;
  [[nodiscard]] LinkState link() const;
  /// The last values read of the mapped registers, by name.
  [[nodiscard]] std::map<std::string, double> registers() const;
  /// "HOST:PORT", for messages.
  [[nodiscard]] std::string where() const;

 private:
  struct Write {
    std::string name;
    int address = 0;
    bool value = false;
  };

  void run();
  /// One cycle: the queued writes, then every read. False with `error` set on the first request that fails;
  /// `broken` tells a dead connection from an exception response.
  bool cycle(void* context, std::string& error, bool& broken);
  void fault(const std::string& error);
  /// Forgets the queued writes (called with mutex_ held).
  void drop_writes();
  void wait(double seconds);

  const ModbusLink link_;
  const std::map<std::string, ModbusPoint> points_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable attempted_;
  bool stopping_ = false;
  bool first_attempt_done_ = false;
  std::deque<Write> writes_;
  std::uint64_t writes_queued_ = 0;  ///< writes ever queued
  std::uint64_t writes_seen_ = 0;    ///< writes sent (or dropped by a fault) before the image's reads began
  std::map<std::string, bool> bits_;
  std::map<std::string, double> registers_;
  LinkState state_;
  std::thread thread_;
};

}  // namespace cellnet::machine
