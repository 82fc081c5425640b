/*
 * script.h - the timed script that drives and checks the base station in
 * tests/sim/basestation_*.sh. gadpp-alert-script plays it (alerts, raw
 * bytes, a robot that follows the paths it receives); gadpp-path-check reads
 * the same file to know which obstacles each path must avoid.
 *
 * One statement per line, `#` comments, times in simulation seconds:
 *   T robot X Y HEADING        put the robot there (it reports from then on)
 *   T follow V                 drive along the newest path at V m/s (0: stop)
 *   T alert SENDER CLUSTER [snapshot] [term N] [seq N] [boot N] [drop]
 *   ev KIND ID circle X Y R [VX VY]
 *   ev KIND ID polygon X Y N x1 y1 ... xN yN   (vertices relative, ccw)
 *                              events of the alert above; KIND is appeared,
 *                              moved, disappeared, reappeared or present
 *   T raw CHANNEL HEX          publish bytes as they are (malformed input)
 *   T badrobot X Y             a robot state from outside the field
 * `drop` marks an alert the base station must refuse (unknown sender,
 * stale seq, outside the field): the checker leaves it out. Seqs default to
 * one more than the sender's last.
 */
#ifndef BS_SCRIPT_H
#define BS_SCRIPT_H

#include <stddef.h>
#include <stdint.h>

#include "gadpp_alert_t.h"

typedef enum bs_cmd_kind {
    BS_CMD_ROBOT,
    BS_CMD_FOLLOW,
    BS_CMD_ALERT,
    BS_CMD_RAW,
    BS_CMD_BADROBOT
} bs_cmd_kind;

typedef struct bs_cmd {
    bs_cmd_kind kind;
    double t;                   ///< simulation seconds
    double x, y, h;             ///< robot pose, or follow speed in x
    gadpp_alert_t alert;        ///< events owned by the script
    int drop;                   ///< the base station must refuse it
    char channel[64];
    uint8_t *raw;               ///< owned
    int raw_len;
} bs_cmd;

typedef struct bs_script {
    int n;
    bs_cmd *cmds;               ///< owned, in file order (times non-decreasing)
} bs_script;

/// Loads a script. Returns 0, or -1 with "path:line: reason" in err.
int bs_script_load(const char *path, bs_script *s, char *err, size_t errlen);

void bs_script_free(bs_script *s);

#endif /* BS_SCRIPT_H */
