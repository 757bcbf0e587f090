// SPDX-License-Identifier: MIT
#include "state/ProgramVariant.h"

#include <osg/Notify>

#include <cstring>

namespace osgTrilinear
{

namespace
{

// Whether the define string of a variant, as osg::State::getDefineString() writes it ("#define
// NAME\n" or "#define NAME VALUE\n" per define that is on), holds name with the value of the top
// of its stack (or lacks it, when the define is off or unset).
bool spellsDefine(const std::string& spelled, const std::string& name,
                  const osg::State::DefineStack::DefineVec& stack)
{
    static const char prefix[] = "#define ";
    const std::size_t prefixLength = sizeof(prefix) - 1;
    const bool on = !stack.empty() && (stack.back().second & osg::StateAttribute::ON);
    const char* s = spelled.data();
    const std::size_t size = spelled.size();
    for (std::size_t line = 0; line < size;)
    {
        const char* end = static_cast<const char*>(std::memchr(s + line, '\n', size - line));
        const std::size_t next = end ? std::size_t(end - s) + 1 : size;
        const std::size_t length = next - line - (end ? 1 : 0);
        const std::size_t head = prefixLength + name.size();
        if (length >= head && std::memcmp(s + line, prefix, prefixLength) == 0 &&
            std::memcmp(s + line + prefixLength, name.data(), name.size()) == 0 &&
            (length == head || s[line + head] == ' '))
        {
            if (!on)
                return false;
            const std::string& value = stack.back().first;
            if (value.empty())
                return length == head;
            return length == head + 1 + value.size() &&
                   std::memcmp(s + line + head + 1, value.data(), value.size()) == 0;
        }
        line = next;
    }
    return !on;
}

} // namespace

bool isCurrentVariant(const osg::Program& program, osg::State& state)
{
    const osg::Program::PerContextProgram* applied = state.getLastAppliedProgramObject();
    if (!applied || applied->getProgram() != &program || applied->needsLink() ||
        !applied->isLinked())
        return false;
    // (OSG validates the program at each apply at the INFO notify level.)
    if (osg::isNotifyEnabled(osg::INFO))
        return false;
    const osg::ShaderDefines& imported = program.getShaderDefines();
    const std::string& spelled = applied->getDefineString();
    // (A mark cleared on the way to a mismatch is cleared by the apply that follows anyway.)
    for (auto& entry : state.getDefineMap().map)
    {
        osg::State::DefineStack& stack = entry.second;
        if (!stack.changed)
            continue;
        stack.changed = false;
        if (imported.count(entry.first) && !spellsDefine(spelled, entry.first, stack.defineVec))
            return false;
    }
    return true;
}

void applyVariant(const osg::Program& program, osg::State& state)
{
    osg::State::DefineMap& defines = state.getDefineMap();
    if (defines.changed)
    {
        defines.updateCurrentDefines();
        defines.changed = false;
    }
    program.osg::Program::apply(state);
    for (auto& entry : defines.map)
        entry.second.changed = false;
}

} // namespace osgTrilinear
