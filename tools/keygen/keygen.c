/* keygen.c - gadpp-keygen OUT: writes a new per-deployment message key
 * (32 bytes from /dev/urandom, mode 0600; see gadpp_host/keyfile.h). Give
 * the same file to the cluster heads, the base station and the robot with
 * --key OUT or GADPP_KEY_FILE=OUT. */
#include <stdio.h>
#include <string.h>

#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>

static const char help[] =
    "gadpp-keygen - writes a new per-deployment message key\n"
    "usage: gadpp-keygen OUT\n"
    "  OUT   the key file to write: 32 random bytes from /dev/urandom, mode 0600; OUT must\n"
    "        not exist. Give the same file to the cluster heads, the base station and the\n"
    "        robot with --key OUT or GADPP_KEY_FILE=OUT\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{NULL, 0}};

int main(int argc, char **argv)
{
    char err[512];
    const char *a, *v;
    gadpp_cli cli;
    int r;
    gadpp_cli_begin(&cli, "gadpp-keygen", help, opts, 1, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0)
        ;
    if (r < 0)
        return cli.status;
    if (argc != cli.operand + 1)
        return gadpp_cli_usage(&cli, "needs OUT, the key file to write");
    if (gadpp_keyfile_create(argv[cli.operand], err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-keygen: %s\n", err);
        return 1;
    }
    return 0;
}
