/*
 * viewpage.h - the replay viewer's page: one self-contained HTML file (its
 * script, style and the run's data inline; no network, no external script,
 * font or image), made from a run (viewlog.h) and its scenario.
 *
 * The page's template is tools/viewer/page.html, compiled into the binary
 * at build time (the make fragment turns it into a C array), so the tool
 * needs no file beside it. The data goes in as one JSON object,
 * window.GADPP_RUN, between the template's two halves; its layout is
 * described at the top of page.html. Every string is escaped for JSON and
 * for the <script> element ("<" as \u003c), so no text from a log or a
 * summary can end the script.
 *
 * Numbers: coordinates rounded to 1 cm, times to 1 ms, angles to 1 mrad.
 * No globals; reentrant.
 */
#ifndef GADPP_VIEWER_VIEWPAGE_H
#define GADPP_VIEWER_VIEWPAGE_H

#include <stddef.h>
#include <stdio.h>

#include <gadpp_host/scenario.h>

#include "viewlog.h"

/// What goes into a page besides the run. Zeroed fields are left out.
typedef struct vw_page_input {
    const vw_run *run;              ///< required
    const gadpp_scenario *scn;      ///< the map, start, goal, sensor nodes; NULL: none drawn
    const char *title;              ///< shown at the top ("paper-50, seed 1")
    const char *log_path;           ///< shown as the source
    const char *summary_json;       ///< summary.json's text, already checked to parse
    const char *summary_problem;    ///< why there is no summary ("" or NULL: none)
} vw_page_input;

/// Writes the whole page to f. Returns 0, or -1 with err on a write error
/// or without a run.
int vw_page_write(FILE *f, const vw_page_input *in, char *err, size_t errlen);

/// Writes s as a JSON string literal safe inside <script> (quotes, control
/// characters, "<", ">" and "&" escaped; bytes >= 0x80 copied as they are).
/// NULL writes null.
void vw_json_string(FILE *f, const char *s);

#endif /* GADPP_VIEWER_VIEWPAGE_H */
