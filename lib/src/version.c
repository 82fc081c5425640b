/*
 * version.c - the version and configuration the library was built with,
 * and the link-time guard that gadpp/config.h refers to.
 */
#include <gadpp/version.h>
#include <gadpp/planner.h>

/* Defined only here, under a name that spells this build's configuration
 * (e.g. gadpp_config_float_ctrl2048); see gadpp/config.h. */
const int GADPP_CONFIG_LINK_GUARD = 1;

const char *gadpp_version(void)
{
    return GADPP_VERSION_STRING;
}

int gadpp_version_number(void)
{
    return GADPP_VERSION_MAJOR * 10000 + GADPP_VERSION_MINOR * 100 + GADPP_VERSION_PATCH;
}

size_t gadpp_config_real_size(void)
{
    return sizeof(gadpp_real);
}

size_t gadpp_config_result_size(void)
{
    return sizeof(gadpp_plan_result);
}
