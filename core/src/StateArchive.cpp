// StateArchive: saving and loading named, typed entries of a StateImage.
#include "mca/StateArchive.hpp"

namespace mca {

std::size_t stateTypeSize(StateType t) {
    switch (t) {
    case StateType::F64:
    case StateType::I64:
    case StateType::U64:
        return 8;
    case StateType::I32:
        return 4;
    case StateType::U16:
        return 2;
    case StateType::U8:
        return 1;
    }
    return 0;
}

const char* toString(StateType t) {
    static const char* const kNames[] = {"float64", "int64", "uint64", "int32", "uint16", "uint8"};
    return kNames[static_cast<int>(t)];
}

StateImage::Entry& StateArchive::add(const std::string& name, StateType t, bool scalar,
                                     std::size_t count) {
    const std::string full = prefix_ + name;
    if (image_.find(full)) throw StateArchiveError("state entry " + full + " listed twice");
    StateImage::Entry& e = image_.entries.emplace_back();
    e.name = full;
    e.type = t;
    e.scalar = scalar;
    e.count = count;
    e.bytes.resize(count * stateTypeSize(t));
    return e;
}

const StateImage::Entry& StateArchive::get(const std::string& name, StateType t,
                                           bool scalar) const {
    const std::string full = prefix_ + name;
    const StateImage::Entry* e = image_.find(full);
    if (!e) throw StateArchiveError("the checkpoint has no entry " + full);
    if (e->type != t || e->scalar != scalar || (scalar && e->count != 1) ||
        e->bytes.size() != e->count * stateTypeSize(t))
        throw StateArchiveError("the checkpoint's entry " + full + " is " +
                                (e->scalar ? "a scalar " : "an array ") + toString(e->type) +
                                ", expected " + (scalar ? "a scalar " : "an array ") + toString(t));
    return *e;
}

void StateArchive::operator()(const std::string& name, std::string& s) {
    std::vector<char> bytes(s.begin(), s.end());
    (*this)(name, bytes);
    if (!saving()) s.assign(bytes.begin(), bytes.end());
}

} // namespace mca
