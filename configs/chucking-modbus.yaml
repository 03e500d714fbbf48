# Paper Fig. 3 against a machining station reached over Modbus TCP: the lathe and the feeder are the machine
# plugin's Modbus backend (io: modbus), each I/O name of the lathe's commands mapped to a coil or a discrete
# input of the station's controller; the arm and the hand are scripted stand-ins. The station here is the
# test suite's Modbus server, which plays the lathe (README: "Machines over Modbus TCP"):
#   build/bin/modbus_lathe_server --port 1502 --parts 2 &
#   cellnet run configs/chucking-modbus.yaml --until-idle
# For a real PLC set modbus.host / modbus.port (and modbus.unit) to the controller's, and the addresses to its
# I/O list (0-based protocol addresses: coil 3 is Modicon 00004, input 5 is 10006, holding 0 is 40001).
cell: chucking-modbus
net: ../nets/fig03_chucking.yaml
devices:
  - name: feeder
    plugin: machine
    params:
      io: modbus
      modbus.host: 127.0.0.1
      modbus.port: 1502
      map.part_ready: input 10
      map.feeder_parts: holding 1
  - name: lathe
    plugin: machine
    params:
      io: modbus
      model: lathe                  # its commands CHUCK, UNCHUCK, RUN over the I/O mapped below
      modbus.host: 127.0.0.1
      modbus.port: 1502
      modbus.poll_s: 0.02
      map.chuck_close: coil 3       # CHUCK sets coil 3 and waits for input 5
      map.cycle_start: coil 4
      map.chuck_closed: input 5
      map.chuck_open: input 6
      map.part_in_chuck: input 7
      map.cycle_done: input 9
      map.parts_machined: holding 0
      map.spindle_rpm: register 0
  - {name: arm, plugin: scripted, params: {duration: 0.5}}
  - {name: hand, plugin: scripted, params: {duration: 0.2}}
