/* keygen.c - gadpp-keygen: the deployment's key files (gadpp_host/keyfile.h,
 * gadpp/kdf.h).
 *
 *   gadpp-keygen OUT                          a new master key (the base station's)
 *   gadpp-keygen --master M --robot OUT       the robot's file: K_path
 *   gadpp-keygen --master M --node ID --cluster C OUT
 *                                             node ID's file: K_node(ID), K_cluster(C)
 *   gadpp-keygen --deploy SCENARIO DIR        a whole deployment in a new folder DIR
 *                                             (mode 0700): master.key, robot.key and
 *                                             node-ID.key for every node of SCENARIO
 *   gadpp-keygen --deploy SCENARIO DIR --rotate OLD --accept-from S --sign-from S
 *                --old-until S                the next key epoch of the deployment in
 *                                             OLD: a fresh master, and every file with
 *                                             the keys of both epochs and the schedule
 *                                             (gadpp/keysched.h)
 *
 * Every file is created mode 0600 and never overwritten. The derived files
 * hold only their process's own keys, so a captured node's file (or flash)
 * signs nothing but that node's own messages and its cluster's.
 *
 * A rotation's new master is fresh random bytes, not derived from the old
 * one: a rotation exists to replace keys that may have leaked, and a new
 * master computable from the old would be leaked with it (kdf.h). A role
 * file derived from a master file of two epochs (--rotate's master.key)
 * carries both epochs' keys and the schedule. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/scenario.h>

static const char help[] =
    "gadpp-keygen - writes a deployment's key files: a master key and the keys derived from it\n"
    "usage: gadpp-keygen OUT\n"
    "       gadpp-keygen --master M --robot OUT\n"
    "       gadpp-keygen --master M --node ID --cluster C OUT\n"
    "       gadpp-keygen --deploy SCENARIO DIR\n"
    "       gadpp-keygen --deploy SCENARIO DIR --rotate OLD --accept-from S --sign-from S\n"
    "                    --old-until S\n"
    "  OUT              the key file to write (mode 0600; must not exist). Alone: 32 random\n"
    "                   bytes from /dev/urandom, the master key, which only the base station holds\n"
    "  --master M       the master key file to derive from (HKDF-SHA256, gadpp/kdf.h)\n"
    "  --robot          OUT gets the robot's key (paths and robot states)\n"
    "  --node ID        OUT gets node ID's own key (its alerts) and, with --cluster C, its\n"
    "  --cluster C      cluster's key (reports and heartbeats)\n"
    "  --deploy SCENARIO DIR  a new folder DIR (mode 0700) with master.key, robot.key and\n"
    "                   node-ID.key for every node of SCENARIO: give it to the processes as\n"
    "                   GADPP_KEY_DIR=DIR\n"
    "  --rotate OLD     with --deploy: DIR gets the next key epoch after the newest in\n"
    "                   OLD/master.key: a fresh master, and every file holds the keys of\n"
    "                   both epochs and the schedule, in seconds of the shared clock:\n"
    "  --accept-from S  receivers accept the new epoch from S on,\n"
    "  --sign-from S    senders sign with it from S on (every process must have its new\n"
    "                   file by then: install it and send the process SIGHUP),\n"
    "  --old-until S    and the old epoch is refused from S on\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--master", 1}, {"--robot", 0}, {"--node", 1},
                                     {"--cluster", 1}, {"--deploy", 1}, {"--rotate", 1},
                                     {"--accept-from", 1}, {"--sign-from", 1},
                                     {"--old-until", 1}, {NULL, 0}};

/* Writes the role file `path` holding the keys kinds[0..n) with ids[0..n),
 * derived from every master of *masters (one per epoch), with its schedule. */
static int write_role(const char *path, const gadpp_keyset *masters,
                      const gadpp_key_kind *kinds, const int32_t *ids, int n)
{
    gadpp_keyset ks;
    char err[600];
    unsigned ep[2];
    int e, i, rc = 0, n_ep = gadpp_keyset_epochs(masters, ep);
    memset(&ks, 0, sizeof ks);
    for (e = 0; e < n_ep && rc == 0; e++)
        for (i = 0; i < n && rc == 0; i++) {
            struct gadpp_keyset_rec *r = &ks.rec[ks.n++];
            r->kind = kinds[i];
            r->id = ids[i];
            r->epoch = (uint16_t)ep[e];
            rc = gadpp_kdf_derive(gadpp_keyset_find_epoch(masters, GADPP_KEY_MASTER, 0, ep[e]),
                                  kinds[i], ids[i], r->key);
        }
    ks.has_schedule = masters->has_schedule;
    ks.schedule = masters->schedule;
    if (rc != 0) {
        fprintf(stderr, "gadpp-keygen: %s: cannot derive the keys\n", path);
    } else if (gadpp_keyset_write(path, &ks, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-keygen: %s\n", err);
        rc = -1;
    }
    gadpp_keyset_wipe(&ks);
    return rc ? 1 : 0;
}

static int load_master(const char *path, gadpp_keyset *ks)
{
    char err[600];
    if (gadpp_keyset_load(path, ks, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-keygen: --master %s\n", err);
        return -1;
    }
    for (int i = 0; i < ks->n; i++)
        if (ks->rec[i].kind != GADPP_KEY_MASTER) {
            fprintf(stderr, "gadpp-keygen: --master %s: a role key file, not a master key\n",
                    path);
            gadpp_keyset_wipe(ks);
            return -1;
        }
    return 0;
}

static int robot_file(const char *path, const gadpp_keyset *master)
{
    static const gadpp_key_kind k[] = {GADPP_KEY_PATH};
    static const int32_t id[] = {0};
    return write_role(path, master, k, id, 1);
}

static int node_file(const char *path, const gadpp_keyset *master, int32_t node, int32_t cluster)
{
    static const gadpp_key_kind k[] = {GADPP_KEY_NODE, GADPP_KEY_CLUSTER};
    int32_t id[2];
    id[0] = node;
    id[1] = cluster;
    return write_role(path, master, k, id, 2);
}

/* The masters of a deployment in DIR: a new one of epoch 1 (rot NULL), or
 * the newest of rot->old's master.key and a fresh one of the next epoch,
 * with rot's schedule. Writes DIR/master.key; *ks gets its records. */
typedef struct rotation {
    const char *old;
    gadpp_key_schedule schedule;
} rotation;

static int deploy_master(const char *dir, const rotation *rot, gadpp_keyset *ks)
{
    char err[600], path[4200];
    gadpp_keyset old;
    unsigned ep[2];
    int n;
    snprintf(path, sizeof path, "%s/" GADPP_KEY_NAME_MASTER, dir);
    if (!rot) {
        if (gadpp_keyfile_create(path, err, sizeof err) != 0) {
            fprintf(stderr, "gadpp-keygen: %s\n", err);
            return -1;
        }
        return load_master(path, ks);
    }
    snprintf(err, sizeof err, "%s/" GADPP_KEY_NAME_MASTER, rot->old);
    if (load_master(err, &old) != 0)
        return -1;
    n = gadpp_keyset_epochs(&old, ep);
    if (ep[n - 1] >= 65535) {
        fprintf(stderr, "gadpp-keygen: --rotate %s: epoch %u is the last one\n", rot->old,
                ep[n - 1]);
        gadpp_keyset_wipe(&old);
        return -1;
    }
    memset(ks, 0, sizeof *ks);
    ks->n = 2;
    ks->rec[0].kind = ks->rec[1].kind = GADPP_KEY_MASTER;
    ks->rec[0].epoch = (uint16_t)ep[n - 1];
    ks->rec[1].epoch = (uint16_t)(ep[n - 1] + 1);
    memcpy(ks->rec[0].key, gadpp_keyset_find_epoch(&old, GADPP_KEY_MASTER, 0, ep[n - 1]),
           GADPP_AUTH_KEY_LEN);
    gadpp_keyset_wipe(&old);
    ks->has_schedule = 1;
    ks->schedule = rot->schedule;
    if (gadpp_keyfile_random(ks->rec[1].key, GADPP_AUTH_KEY_LEN, err, sizeof err) != 0 ||
        gadpp_keyset_write(path, ks, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-keygen: %s\n", err);
        gadpp_keyset_wipe(ks);
        return -1;
    }
    fprintf(stderr, "gadpp-keygen: %s: epochs %u -> %u\n", dir, ep[n - 1], ep[n - 1] + 1);
    return 0;
}

static int deploy(const char *scn_path, const char *dir, const rotation *rot)
{
    gadpp_scenario s;
    gadpp_keyset ks;
    char err[600], path[4200];
    int i, rc = 0;
    if (gadpp_scenario_load(scn_path, &s, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-keygen: %s\n", err);
        return 1;
    }
    if (mkdir(dir, 0700) != 0) {
        fprintf(stderr, "gadpp-keygen: --deploy %s: cannot create the folder: %s\n", dir,
                strerror(errno));
        gadpp_scenario_free(&s);
        return 1;
    }
    if (deploy_master(dir, rot, &ks) != 0) {
        gadpp_scenario_free(&s);
        return 1;
    }
    snprintf(path, sizeof path, "%s/" GADPP_KEY_NAME_ROBOT, dir);
    rc = robot_file(path, &ks);
    for (i = 0; i < s.n_nodes && rc == 0; i++) {
        char name[32];
        snprintf(name, sizeof name, GADPP_KEY_NAME_NODE, s.nodes[i].id);
        snprintf(path, sizeof path, "%s/%s", dir, name);
        rc = node_file(path, &ks, s.nodes[i].id, s.nodes[i].cluster);
    }
    gadpp_keyset_wipe(&ks);
    gadpp_scenario_free(&s);
    return rc;
}

int main(int argc, char **argv)
{
    char err[600];
    const char *a, *v, *master_path = NULL, *deploy_scn = NULL;
    long node = -1, cluster = -1;
    int robot = 0, r, have_times = 0;
    double t_accept = 0, t_sign = 0, t_old = 0;
    rotation rot;
    gadpp_cli cli;
    gadpp_cli_begin(&cli, "gadpp-keygen", help, opts, 1, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--master"))
            master_path = v;
        else if (!strcmp(a, "--robot"))
            robot = 1;
        else if (!strcmp(a, "--node")) {
            if (gadpp_cli_long("gadpp-keygen", a, v, 1, 999, &node) != 0)
                return 2;
        } else if (!strcmp(a, "--cluster")) {
            if (gadpp_cli_long("gadpp-keygen", a, v, 0, 20000, &cluster) != 0)
                return 2;
        } else if (!strcmp(a, "--deploy"))
            deploy_scn = v;
        else if (!strcmp(a, "--rotate"))
            rot.old = v, have_times |= 8;
        else if (!strcmp(a, "--accept-from") || !strcmp(a, "--sign-from") ||
                 !strcmp(a, "--old-until")) {
            double *t = a[2] == 'a' ? &t_accept : a[2] == 's' ? &t_sign : &t_old;
            if (gadpp_cli_number("gadpp-keygen", a, v, 0, 1e9, t) != 0)
                return 2;
            have_times |= a[2] == 'a' ? 1 : a[2] == 's' ? 2 : 4;
        }
    }
    if (r < 0)
        return cli.status;
    if (argc != cli.operand + 1)
        return gadpp_cli_usage(&cli, "needs OUT, the key file (or with --deploy, the folder) to write");
    if (have_times && have_times != 15)
        return gadpp_cli_usage(&cli, "--rotate OLD needs --accept-from, --sign-from and "
                               "--old-until, and they need --rotate");
    if (have_times && !deploy_scn)
        return gadpp_cli_usage(&cli, "--rotate goes with --deploy SCENARIO DIR");
    if (deploy_scn) {
        if (master_path || robot || node >= 0 || cluster >= 0)
            return gadpp_cli_usage(&cli, "--deploy takes no other option but --rotate's");
        if (have_times) {
            rot.schedule.accept_from_us = (int64_t)(t_accept * 1e6 + 0.5);
            rot.schedule.sign_from_us = (int64_t)(t_sign * 1e6 + 0.5);
            rot.schedule.old_until_us = (int64_t)(t_old * 1e6 + 0.5);
            if (gadpp_key_schedule_check(&rot.schedule) != 0)
                return gadpp_cli_usage(&cli, "--accept-from <= --sign-from <= --old-until, "
                                       "or senders would sign with a key nobody accepts");
        }
        return deploy(deploy_scn, argv[cli.operand], have_times ? &rot : NULL);
    }
    if (!master_path) {
        if (robot || node >= 0 || cluster >= 0)
            return gadpp_cli_usage(&cli, "--robot and --node derive from a master: give --master M");
        if (gadpp_keyfile_create(argv[cli.operand], err, sizeof err) != 0) {
            fprintf(stderr, "gadpp-keygen: %s\n", err);
            return 1;
        }
        return 0;
    }
    if (robot == (node >= 0))
        return gadpp_cli_usage(&cli, "--master takes exactly one of --robot and --node ID");
    if ((node >= 0) != (cluster >= 0))
        return gadpp_cli_usage(&cli, "--node ID needs --cluster C (the node's cluster)");
    {
        gadpp_keyset ks;
        int rc;
        if (load_master(master_path, &ks) != 0)
            return 1;
        rc = robot ? robot_file(argv[cli.operand], &ks)
                   : node_file(argv[cli.operand], &ks, (int32_t)node, (int32_t)cluster);
        gadpp_keyset_wipe(&ks);
        return rc;
    }
}
