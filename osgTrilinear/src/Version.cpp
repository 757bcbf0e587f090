// SPDX-License-Identifier: MIT
#include <osgTrilinear/Version>

extern "C"
{

    const char* osgTrilinearGetVersion()
    {
        return OSGTRILINEAR_VERSION_STRING;
    }

    const char* osgTrilinearGetLibraryName()
    {
        return "osgTrilinear Library";
    }
}
