// SPDX-License-Identifier: MIT
#include "Registry.h"

#include <OpenThreads/ScopedLock>

#include <algorithm>

namespace osgTrilinear
{

Registry& Registry::instance()
{
    static Registry* registry = new Registry;
    return *registry;
}

bool Registry::firstNotice(const osg::Referenced* subject, const std::string& topic)
{
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_notices);
    // (Subjects gone are forgotten: their addresses may be taken by new ones.)
    _said.erase(
        std::remove_if(_said.begin(), _said.end(),
                       [](const std::pair<osg::observer_ptr<const osg::Referenced>, std::string>& s)
                       { return !s.first.valid(); }),
        _said.end());
    for (const auto& s : _said)
        if (s.first.get() == subject && s.second == topic)
            return false;
    _said.emplace_back(subject, topic);
    return true;
}

bool Registry::firstNotice(unsigned int contextID, const std::string& topic)
{
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_notices);
    const auto said = std::make_pair(contextID, topic);
    if (std::find(_saidForContexts.begin(), _saidForContexts.end(), said) != _saidForContexts.end())
        return false;
    _saidForContexts.push_back(said);
    return true;
}

} // namespace osgTrilinear
