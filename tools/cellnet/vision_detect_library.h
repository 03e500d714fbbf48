// SPDX-License-Identifier: Apache-2.0
/* The boundary between `cellnet vision detect` (its options, parsed in the cellnet binary) and its body, the part
 * detector on image files, which lives in libcellnet_vision_command.so so that only this command loads OpenCV's
 * image codecs and what they pull in (GDAL, poppler, HDF5, ...). Both sides are built from one tree; the
 * request still carries its version and size, and no C++ type crosses, so a stale library is refused cleanly.
 *
 * Threading: the entry runs on the caller's thread and blocks until every image is done.
 */
#ifndef CELLNET_TOOLS_VISION_DETECT_LIBRARY_H
#define CELLNET_TOOLS_VISION_DETECT_LIBRARY_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The file the cellnet binary looks for in its own library directories. */
#define CELLNET_VISION_COMMAND_LIBRARY "libcellnet_vision_command.so"
/** Name of the exported entry function. */
#define CELLNET_VISION_DETECT_ENTRY_NAME "cellnet_vision_detect_main"
/** The request layout this header describes; the library refuses another. */
#define CELLNET_VISION_DETECT_VERSION 1u

/** Which pixels belong to parts. */
typedef enum cellnet_vision_polarity {
  CELLNET_VISION_POLARITY_AUTO = 0,
  CELLNET_VISION_POLARITY_BRIGHT = 1,
  CELLNET_VISION_POLARITY_DARK = 2,
} cellnet_vision_polarity;

/** What `cellnet vision detect` was asked; a negative number means the detector's default. */
typedef struct cellnet_vision_detect_request {
  uint32_t version;          /**< CELLNET_VISION_DETECT_VERSION */
  uint32_t size;             /**< sizeof(cellnet_vision_detect_request) */
  const char* const* images; /**< the IMAGE arguments, in order */
  size_t image_count;
  int json;                  /**< non-zero: print the JSON list instead of the text */
  double threshold;          /**< fixed grey level 0..255; negative: Otsu's threshold */
  cellnet_vision_polarity polarity;
  double min_area_px;        /**< negative: the detector's default */
  double min_contrast;       /**< negative: the detector's default */
  const char* annotate;      /**< the --annotate file, or NULL; the caller has checked it goes with one image */
} cellnet_vision_detect_request;

/** Detects the parts of every image, prints the report on stdout and the errors on stderr; returns the exit code
 * (0, or 1 when an image could not be read or the annotated image not written). */
typedef int (*cellnet_vision_detect_fn)(const cellnet_vision_detect_request* request);

#ifdef __cplusplus
}
#endif

#endif
