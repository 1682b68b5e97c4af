// The header compiles as C++ (built with -std=c++11 -pedantic -Werror): extern "C",
// and houle_status is an enum with int32_t underneath.
#include "houle.h"

#include <cstdio>
#include <cstring>
#include <type_traits>

static_assert(sizeof(houle_status) == sizeof(int32_t), "houle_status is 32 bits");
static_assert(std::is_enum<houle_status>::value, "houle_status is an enum in C++");

int main()
{
    houle_sim *sim = nullptr;
    double t = 0.0;
    const houle_status s = houle_time(sim, &t);
    std::printf("houle %s: houle_time(NULL) -> %s: %s\n", houle_version(), houle_status_name(s),
                houle_last_error_message());
    houle_destroy(sim);
    return s == HOULE_ERR_NULL_ARGUMENT && std::strlen(houle_last_error_message()) > 0 ? 0 : 1;
}
