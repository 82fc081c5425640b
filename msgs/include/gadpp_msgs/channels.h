/*
 * channels.h - LCM channel names and reserved sender ids (msgs/gadpp.lcm).
 */
#ifndef GADPP_HOST_CHANNELS_H
#define GADPP_HOST_CHANNELS_H

#ifdef __cplusplus
extern "C" {
#endif

#define GADPP_CHAN_TRUTH "GADPP_TRUTH"
#define GADPP_CHAN_REPORT "GADPP_REPORT"
#define GADPP_CHAN_HEARTBEAT "GADPP_HEARTBEAT"
#define GADPP_CHAN_ALERT "GADPP_ALERT"
#define GADPP_CHAN_ROBOT_STATE "GADPP_ROBOT_STATE"
#define GADPP_CHAN_PATH "GADPP_PATH"
#define GADPP_CHAN_SCAN "GADPP_SCAN"
#define GADPP_CHAN_TRACKS "GADPP_TRACKS"
#define GADPP_CHAN_ROBOT_TRACKS "GADPP_ROBOT_TRACKS"

/// Sender ids: sensor nodes use 1..999.
#define GADPP_SENDER_NODE_MAX 999
#define GADPP_SENDER_BASESTATION 1000
#define GADPP_SENDER_ROBOT 2000
#define GADPP_SENDER_WORLD 2001

/// Default LCM URL for runs: multicast with ttl=0 (never leaves the host),
/// with a receive buffer large enough for bursts (with the kernel's default
/// buffer, 3 000 to 5 000 of 10 000 back-to-back messages arrived on this
/// machine even with unlimited subscription queues; with 4 MiB, all).
#define GADPP_LCM_URL_DEFAULT "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_CHANNELS_H */
