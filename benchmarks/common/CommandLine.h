// SPDX-License-Identifier: MIT
// The command line of the benchmark programs: options with whole, real or text values, --help,
// and a clear message for anything else.
#pragma once

#include <functional>
#include <string>

namespace benchsupport
{

/** Walks the arguments of main(); an option's handler reads the values that follow it. */
class CommandLine
{
public:
    CommandLine(int argc, char** argv, std::string usage);

    /** Calls option(name) for each argument. --help and -h print the usage; an argument the
     *  handler refuses (returns false for) prints "bad argument" and the usage. Returns -1 when
     *  every argument was taken, else the exit status for main(): 0 after --help, 2 after a bad
     *  argument. */
    int parse(const std::function<bool(const std::string& name)>& option);

    /** The next argument as a whole number of at least min; false when there is none, it is
     *  not a number or it is smaller. */
    bool integer(int& out, int min = 1);
    /** The next argument as a real number in (low, high]. */
    bool real(double& out, double low, double high);
    /** The next argument as it is. */
    bool text(std::string& out);

    void printUsage() const;

private:
    int _argc;
    char** _argv;
    int _next = 1;
    std::string _usage;
};

} // namespace benchsupport
