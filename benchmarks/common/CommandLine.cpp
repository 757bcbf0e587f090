// SPDX-License-Identifier: MIT
#include "CommandLine.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace benchsupport
{

CommandLine::CommandLine(int argc, char** argv, std::string usage)
    : _argc(argc), _argv(argv), _usage(std::move(usage))
{
}

void CommandLine::printUsage() const
{
    std::printf("%s\n", _usage.c_str());
}

int CommandLine::parse(const std::function<bool(const std::string& name)>& option)
{
    while (_next < _argc)
    {
        const std::string name = _argv[_next++];
        if (name == "--help" || name == "-h")
        {
            printUsage();
            return 0;
        }
        if (!option(name))
        {
            std::fprintf(stderr, "bad argument: %s\n", name.c_str());
            printUsage();
            return 2;
        }
    }
    return -1;
}

bool CommandLine::integer(int& out, int min)
{
    if (_next >= _argc)
        return false;
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(_argv[_next++], &end, 10);
    if (errno || !end || *end || value < min || value > 1000000000L)
        return false;
    out = int(value);
    return true;
}

bool CommandLine::real(double& out, double low, double high)
{
    if (_next >= _argc)
        return false;
    char* end = nullptr;
    const double value = std::strtod(_argv[_next++], &end);
    if (!end || *end || !(value > low && value <= high))
        return false;
    out = value;
    return true;
}

bool CommandLine::text(std::string& out)
{
    if (_next >= _argc)
        return false;
    out = _argv[_next++];
    return true;
}

} // namespace benchsupport
