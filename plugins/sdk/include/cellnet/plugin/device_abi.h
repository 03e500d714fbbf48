// SPDX-License-Identifier: Apache-2.0
/* The one C header a cellnet device plugin needs.
 *
 * A plugin is a shared library that exports one function, `cellnet_device_entry`, returning a table of
 * function pointers. The table starts with the ABI version and its own size, and only ever grows at the
 * end, so a host can tell what a plugin built against an older release provides. No C++ type crosses
 * this boundary; results are plain C codes. The host passes its functions in `cellnet_host`.
 *
 * Threading: the host calls every function of one device from one thread (the device's host thread or
 * process); the host functions may be called from that thread only, except emit_status and emit_signal,
 * which are safe from any thread of the plugin.
 */
#ifndef CELLNET_PLUGIN_DEVICE_ABI_H
#define CELLNET_PLUGIN_DEVICE_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The ABI this header describes; a host refuses a plugin built for another. */
#define CELLNET_DEVICE_ABI_VERSION 1u
/** Name of the exported entry function. */
#define CELLNET_DEVICE_ENTRY_NAME "cellnet_device_entry"

/** What a lifecycle or cyclic call returns. */
typedef enum cellnet_result {
  CELLNET_OK = 0,         /**< go on */
  CELLNET_ERROR = 1,      /**< the call failed; the host raises an alarm for the device */
  CELLNET_DEACTIVATE = 2, /**< the device asks to be deactivated (e.g. it lost its hardware) */
} cellnet_result;

/** The kind of a status report about a command. */
typedef enum cellnet_status_kind {
  CELLNET_STATUS_DONE = 0,     /**< the command ended well: its place's output transition may fire */
  CELLNET_STATUS_FAILED = 1,   /**< the command failed: the net's `failed:PLACE` gate becomes true */
  CELLNET_STATUS_PROGRESS = 2, /**< still running; `progress` in [0, 1] */
} cellnet_status_kind;

/** What a device knows of its last command, asked after a reconnect so nothing runs twice. */
typedef enum cellnet_command_state {
  CELLNET_COMMAND_NONE = 0,     /**< never received a command */
  CELLNET_COMMAND_RUNNING = 1,  /**< received, not finished */
  CELLNET_COMMAND_DONE = 2,     /**< finished well */
  CELLNET_COMMAND_FAILED = 3,   /**< finished with a failure */
} cellnet_command_state;

/** A name and a value, both text. */
typedef struct cellnet_param {
  const char* key;
  const char* value;
} cellnet_param;

/** A subtask sent when a token enters an action place. Strings are valid only during take_command. */
typedef struct cellnet_command {
  uint64_t seq;            /**< unique per command of the cell; status reports name it */
  const char* place;       /**< the action place, e.g. "loading/grasp" */
  const char* command;     /**< e.g. "GRASP" */
  const char* program;     /**< sequence-program file, "" when none */
  const char* positions;   /**< position-data file, "" when none */
  const cellnet_param* params;
  size_t param_count;
} cellnet_command;

/** The type of a declared device parameter (how its text value is read). */
typedef enum cellnet_param_type {
  CELLNET_PARAM_NUMBER = 0,  /**< a finite number, e.g. "2.5" */
  CELLNET_PARAM_INTEGER = 1, /**< a whole number, e.g. "3" */
  CELLNET_PARAM_SECONDS = 2, /**< a duration in seconds >= 0, e.g. "0.5" */
  CELLNET_PARAM_BOOL = 3,    /**< true/false (also yes/no, on/off, 1/0) */
  CELLNET_PARAM_STRING = 4,  /**< any text */
  CELLNET_PARAM_PATH = 5,    /**< a file or folder; a relative one is named from the cell configuration's folder */
  CELLNET_PARAM_NUMBERS = 6, /**< numbers separated by spaces or commas, e.g. "150 330 0" */
  CELLNET_PARAM_CHOICE = 7,  /**< one word of `choices`, e.g. "trajectory" of "trajectory|tracking" */
} cellnet_param_type;

/** One parameter a device declares. A name ending in ".*" declares a family ("duration.*": duration.GRASP, ...). */
typedef struct cellnet_param_spec {
  const char* name;
  cellnet_param_type type;
  const char* default_value; /**< as a cell file would write it; NULL when the parameter has none */
  const char* help;          /**< one line */
  double min;                /**< numbers, integers, seconds and each element of a list: the least value allowed */
  double max;                /**< ... and the greatest */
  uint32_t count;            /**< numbers: how many exactly (0: any number of them, at least one) */
  const char* choices;       /**< choice: the words allowed, separated by '|'; NULL otherwise */
} cellnet_param_spec;

/** A device's declared parameters: `size` is sizeof(cellnet_param_spec) the plugin was built with. */
typedef struct cellnet_param_table {
  uint32_t size;
  uint32_t count;
  const cellnet_param_spec* specs;
} cellnet_param_table;

/** Functions the host gives a device. `context` is passed back unchanged. */
typedef struct cellnet_host {
  void* context;
  /** Reports the status of command `seq`; `message` may be NULL. */
  void (*emit_status)(void* context, uint64_t seq, cellnet_status_kind kind, double progress, const char* message);
  /** Sets a signal of the net, named `DEVICE.NAME` by the host (0 is false, anything else true). */
  void (*emit_signal)(void* context, const char* name, double value);
  /** Records sensor values for tracing; never changes the net. */
  void (*emit_sample)(void* context, const char* name, const double* values, size_t count);
  /** Reads a shared variable; returns the number of values read, or -1 when it does not exist. */
  int (*read_variable)(void* context, const char* name, double* values, size_t count);
  /** Writes a shared variable; returns 0, or -1 when refused (the device does not hold its mutex place). */
  int (*write_variable)(void* context, const char* name, const double* values, size_t count);
  /** Logs a line; level 0 debug, 1 info, 2 warning, 3 error. */
  void (*log)(void* context, int level, const char* message);
  /** The cell's clock in seconds (simulated time, scaled, in a simulation). */
  double (*now)(void* context);
} cellnet_host;

/** The table a plugin returns. New members are only ever appended. */
typedef struct cellnet_device_api {
  uint32_t abi_version; /**< CELLNET_DEVICE_ABI_VERSION the plugin was built with */
  uint32_t size;        /**< sizeof(cellnet_device_api) the plugin was built with */
  const char* kind;     /**< the device kind, e.g. "timer" */
  /** Makes one device instance; NULL on failure. `host` outlives the device. */
  void* (*create)(const cellnet_host* host, const char* name);
  void (*destroy)(void* device);
  /** Reads parameters; on failure writes a message (at most error_size bytes, NUL-terminated). */
  cellnet_result (*configure)(void* device, const cellnet_param* params, size_t count, char* error, size_t error_size);
  cellnet_result (*activate)(void* device);
  cellnet_result (*deactivate)(void* device);
  /** Starts a command; the device reports its end with emit_status. Must not block. */
  cellnet_result (*take_command)(void* device, const cellnet_command* command);
  /** Called cyclically by the host; advances the device's work. Must not block. */
  cellnet_result (*step)(void* device, double now);
  /** Stops all motion at once (emergency stop, alarm handling, lost supervisor). */
  void (*stop)(void* device);
  /** The state of the last command received; writes its seq (0 when none). */
  cellnet_command_state (*last_command)(void* device, uint64_t* seq);
  /* Appended after ABI 1's first release: present when `size` covers it (an older plugin's table ends above). */
  /** The parameters the device declares, without creating one; NULL when it declares none (nothing is checked). */
  const cellnet_param_table* (*describe_params)(void);
} cellnet_device_api;

/** The signature of the exported entry function. */
typedef const cellnet_device_api* (*cellnet_device_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* CELLNET_PLUGIN_DEVICE_ABI_H */
