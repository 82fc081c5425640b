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
 *
 * Every file is created mode 0600 and never overwritten. The derived files
 * hold only their process's own keys, so a captured node's file (or flash)
 * signs nothing but that node's own messages and its cluster's. */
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
    "  OUT              the key file to write (mode 0600; must not exist). Alone: 32 random\n"
    "                   bytes from /dev/urandom, the master key, which only the base station holds\n"
    "  --master M       the master key file to derive from (HKDF-SHA256, gadpp/kdf.h)\n"
    "  --robot          OUT gets the robot's key (paths and robot states)\n"
    "  --node ID        OUT gets node ID's own key (its alerts) and, with --cluster C, its\n"
    "  --cluster C      cluster's key (reports and heartbeats)\n"
    "  --deploy SCENARIO DIR  a new folder DIR (mode 0700) with master.key, robot.key and\n"
    "                   node-ID.key for every node of SCENARIO: give it to the processes as\n"
    "                   GADPP_KEY_DIR=DIR\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--master", 1}, {"--robot", 0}, {"--node", 1},
                                     {"--cluster", 1}, {"--deploy", 1}, {NULL, 0}};

/* Writes the role file `path` holding the keys kinds[0..n) with ids[0..n). */
static int write_role(const char *path, const uint8_t master[GADPP_AUTH_KEY_LEN],
                      const gadpp_key_kind *kinds, const int32_t *ids, int n)
{
    gadpp_keyset ks;
    char err[600];
    int i, rc = 0;
    memset(&ks, 0, sizeof ks);
    for (i = 0; i < n && rc == 0; i++) {
        ks.rec[i].kind = kinds[i];
        ks.rec[i].id = ids[i];
        rc = gadpp_kdf_derive(master, kinds[i], ids[i], ks.rec[i].key);
    }
    ks.n = n;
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
    if (!gadpp_keyset_find(ks, GADPP_KEY_MASTER, 0)) {
        fprintf(stderr, "gadpp-keygen: --master %s: a role key file, not a master key\n", path);
        gadpp_keyset_wipe(ks);
        return -1;
    }
    return 0;
}

static int robot_file(const char *path, const uint8_t *master)
{
    static const gadpp_key_kind k[] = {GADPP_KEY_PATH};
    static const int32_t id[] = {0};
    return write_role(path, master, k, id, 1);
}

static int node_file(const char *path, const uint8_t *master, int32_t node, int32_t cluster)
{
    static const gadpp_key_kind k[] = {GADPP_KEY_NODE, GADPP_KEY_CLUSTER};
    int32_t id[2];
    id[0] = node;
    id[1] = cluster;
    return write_role(path, master, k, id, 2);
}

static int deploy(const char *scn_path, const char *dir)
{
    gadpp_scenario s;
    gadpp_keyset ks;
    char err[600], path[4200];
    const uint8_t *master;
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
    snprintf(path, sizeof path, "%s/" GADPP_KEY_NAME_MASTER, dir);
    if (gadpp_keyfile_create(path, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-keygen: %s\n", err);
        gadpp_scenario_free(&s);
        return 1;
    }
    if (load_master(path, &ks) != 0) {
        gadpp_scenario_free(&s);
        return 1;
    }
    master = gadpp_keyset_find(&ks, GADPP_KEY_MASTER, 0);
    snprintf(path, sizeof path, "%s/" GADPP_KEY_NAME_ROBOT, dir);
    rc = robot_file(path, master);
    for (i = 0; i < s.n_nodes && rc == 0; i++) {
        char name[32];
        snprintf(name, sizeof name, GADPP_KEY_NAME_NODE, s.nodes[i].id);
        snprintf(path, sizeof path, "%s/%s", dir, name);
        rc = node_file(path, master, s.nodes[i].id, s.nodes[i].cluster);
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
    int robot = 0, r;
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
    }
    if (r < 0)
        return cli.status;
    if (argc != cli.operand + 1)
        return gadpp_cli_usage(&cli, "needs OUT, the key file (or with --deploy, the folder) to write");
    if (deploy_scn) {
        if (master_path || robot || node >= 0 || cluster >= 0)
            return gadpp_cli_usage(&cli, "--deploy takes no other option");
        return deploy(deploy_scn, argv[cli.operand]);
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
        rc = robot ? robot_file(argv[cli.operand], gadpp_keyset_find(&ks, GADPP_KEY_MASTER, 0))
                   : node_file(argv[cli.operand], gadpp_keyset_find(&ks, GADPP_KEY_MASTER, 0),
                               (int32_t)node, (int32_t)cluster);
        gadpp_keyset_wipe(&ks);
        return rc;
    }
}
