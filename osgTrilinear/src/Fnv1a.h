// SPDX-License-Identifier: MIT
// The FNV-1a hash the nodekit's signatures and path keys mix their values into (internal).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace osgTrilinear
{

struct Fnv1a
{
    static constexpr std::uint64_t Offset = 1469598103934665603ull;
    static constexpr std::uint64_t Prime = 1099511628211ull;

    std::uint64_t value = Offset;

    void mix(std::uint64_t v) { value = (value ^ v) * Prime; }
    void mix(const void* p) { mix(std::uint64_t(reinterpret_cast<std::uintptr_t>(p))); }
    /** The bits of a float or double. */
    template <typename Real> void mixBits(Real r)
    {
        static_assert(sizeof(Real) <= sizeof(std::uint64_t), "a float or a double");
        std::uint64_t v = 0;
        std::memcpy(&v, &r, sizeof(r));
        mix(v);
    }
};

} // namespace osgTrilinear
