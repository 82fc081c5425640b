/*
 * main_m4.c - the sensor node on the Cortex-M4F: the same fw_node as
 * gadpp-node, over the board's HAL (hal_m4.c). The node lives in .bss.
 *
 * Under QEMU (FW_M4_RUN_US > 0) it runs for that much board time, then
 * prints its counters through semihosting and exits with 0 when it elected
 * itself head of its (otherwise empty) cluster and sent without error; on a
 * board (FW_M4_RUN_US = 0) the loop never returns. It says at boot whether
 * it authenticates (its keys in the key page, hal_m4.h) or runs insecure
 * (the page's insecure record), and exits with 4, before running, when the
 * page holds no usable record (erased, damaged, or another node's).
 */
#include <stdio.h>
#include <fw/node.h>
#include "hal_m4.h"
#include "port.h"

#ifndef FW_M4_RUN_US
#define FW_M4_RUN_US 0
#endif

static fw_node node;

int main(void)
{
    fw_hal hal;
    uint32_t crc, over, junk;
    int rc, keyed;

    /* the stack meter: the 8 KiB thread stack must hold the MACs' SHA-256 too */
    gadpp_port_stack_paint();
    if (fw_m4_hal_init(&hal, FW_M4_RUN_US) < 0) {
        int st = fw_m4_key_status();
        printf("fw-m4: key page at 0x%08lx %s: not running\n", (unsigned long)FW_M4_KEY_ADDR,
               st == FW_M4_KEYPAGE_NONE ? "is empty (no keys; gadpp-fw-keypage --insecure to run "
                                          "without)"
               : st == FW_M4_KEYS_FOREIGN ? "holds another node's keys"
                                          : "is damaged (marker set, record bad)");
        return 4;
    }
    keyed = fw_m4_key_status() == FW_M4_KEYPAGE_KEY;
    printf(keyed ? "fw-m4: auth on: keys from the key page; frames signed, MACs verified\n"
                 : "fw-m4: INSECURE: the key page says run without keys; frames sent unsigned, "
                   "none verified (as gadpp-node --insecure)\n");
    if ((rc = fw_node_init(&node, &hal)) < 0) {
        printf("fw-m4: init failed: %d\n", rc);
        return 2;
    }
    if ((rc = fw_m4_take_keys(&node)) < 0) {
        printf("fw-m4: the keys were rejected: %d\n", rc);
        return 4;
    }
    {   /* the boot just saved the config page: it must read back */
        fw_config back;
        int ok = hal.config_load(hal.ctx, &back) == 0 && back.magic == FW_CONFIG_MAGIC &&
                 back.boot_count == node.cfg.boot_count;
        printf("fw-m4: config page %s (boot_count %lu)\n", ok ? "ok" : "BAD",
               (unsigned long)back.boot_count);
        if (!ok)
            return 3;
    }
    rc = fw_node_run(&node);
    fw_m4_frame_stats(&crc, &over, &junk);
    printf("fw-m4: node %d cluster %d boot %lu state %d term %ld rc %d\n", (int)node.me.id,
           (int)node.me.cluster, (unsigned long)node.cfg.boot_count, (int)node.state,
           (long)node.head_term, rc);
    printf("fw-m4: tx_ok %lu tx_errors %lu reports %lu detections %lu alerts %lu snapshots %lu\n",
           (unsigned long)node.stats.tx_ok, (unsigned long)node.stats.tx_errors,
           (unsigned long)node.stats.reports, (unsigned long)node.stats.detections,
           (unsigned long)node.stats.alerts, (unsigned long)node.stats.snapshots);
    printf("fw-m4: rx_ok %lu rx_replayed %lu rx_malformed %lu auth_failed %lu uart crc_errors %lu "
           "oversize %lu junk %lu\n", (unsigned long)node.stats.rx_ok,
           (unsigned long)node.stats.rx_replayed, (unsigned long)node.stats.rx_malformed,
           (unsigned long)node.stats.rx_auth_failed, (unsigned long)crc, (unsigned long)over,
           (unsigned long)junk);
    printf("fw-m4: stack depth %lu of %lu B\n", (unsigned long)gadpp_port_stack_depth(),
           (unsigned long)gadpp_port_stack_size());
    return rc == 0 && node.state == FW_STATE_HEAD && node.stats.tx_errors == 0 &&
                   node.stats.tx_ok > 0 ? 0 : 1;
}
