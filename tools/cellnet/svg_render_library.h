// SPDX-License-Identifier: Apache-2.0
/* The boundary between `cellnet export --to svg` and Graphviz's layout and SVG drawing, which live in
 * libcellnet_svg_render.so so that only this command maps Graphviz (libgvc, libcgraph and theirs). Plain C: a
 * DOT text in, an SVG text or a message out, both allocated with malloc for the caller to free.
 *
 * Threading: not thread-safe (Graphviz's context is process-wide); blocks for the layout.
 */
#ifndef CELLNET_TOOLS_SVG_RENDER_LIBRARY_H
#define CELLNET_TOOLS_SVG_RENDER_LIBRARY_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The file the cellnet binary looks for in its own library directories. */
#define CELLNET_SVG_RENDER_LIBRARY "libcellnet_svg_render.so"
/** Name of the exported entry function. */
#define CELLNET_SVG_RENDER_ENTRY_NAME "cellnet_render_svg_main"

/** Lays `dot` out with the dot engine and draws it as SVG. 0: `*svg` holds `*length` bytes (and a NUL after them);
 * otherwise `*error` holds why, for the user. The caller frees whichever was set with free(). */
typedef int (*cellnet_render_svg_fn)(const char* dot, char** svg, size_t* length, char** error);

#ifdef __cplusplus
}
#endif

#endif
