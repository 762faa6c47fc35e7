// An insert-only hash map with open addressing (linear probing, power-of-two capacity, at most
// half full) for the cutter's construction keys: one contiguous array, so a lookup is one cache
// line where a node-based map chases a pointer, and nothing is freed per entry. The values a
// caller stores do not depend on the table's layout (ids are handed out by the caller in insertion
// order), so results do not depend on the hash either.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace avis::bsp {

template <class Key, class Value, class Hash>
class FlatMap {
public:
    // The value stored for `key`, inserting `value` when the key is new; second: true when new.
    std::pair<Value, bool> try_emplace(const Key& key, Value value) {
        if (2 * (used_ + 1) > slots_.size()) grow();
        const size_t mask = slots_.size() - 1;
        for (size_t i = Hash{}(key) & mask;; i = (i + 1) & mask) {
            Slot& s = slots_[i];
            if (!s.full) {
                s = {key, value, true};
                ++used_;
                return {value, true};
            }
            if (s.key == key) return {s.value, false};
        }
    }

    size_t size() const { return used_; }
    // Room for n keys without growing.
    void reserve(size_t n) {
        while (2 * n > slots_.size()) grow();
    }

private:
    struct Slot {
        Key key{};
        Value value{};
        bool full = false;
    };

    void grow() {
        std::vector<Slot> old(slots_.empty() ? 64 : 2 * slots_.size());
        old.swap(slots_);
        const size_t mask = slots_.size() - 1;
        for (const Slot& s : old) {
            if (!s.full) continue;
            size_t i = Hash{}(s.key) & mask;
            while (slots_[i].full) i = (i + 1) & mask;
            slots_[i] = s;
        }
    }

    std::vector<Slot> slots_;
    size_t used_ = 0;
};

}  // namespace avis::bsp
