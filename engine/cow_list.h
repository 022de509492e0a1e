#pragma once
// A list whose elements are shared between copies until one copy writes to them.
//
// SceneDesc keeps its meshes and images in CowLists: the viewer hands the renderer a copy of the
// scene on every edit (dragging an object sends one per frame), and copying an 871k-triangle
// dragon each time would stall the UI. Copying a CowList copies only pointers.
//
// Reading is the default: operator[], front(), back() and iteration give const references,
// even on a non-const list, so reading never copies. Writing is explicit: edit(i) (and
// edit_back()) first clones the element if another list still shares it, so no copy ever sees
// another copy's writes. shared(i) gives the element's identity: the renderer caches per-mesh
// work (BVHs) by it, and because the cache holds the pointer, a later edit() clones first and
// the cache cannot go stale.
//
// Rule that keeps this sound: do not keep the reference edit() returns across a copy of the
// list (a write through it after the copy would reach both).
#include <cstddef>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <utility>
#include <vector>

namespace ptcr {

template <class T>
class CowList {
public:
    CowList() = default;
    CowList(std::initializer_list<T> init) {
        for (const T& v : init) push_back(v);
    }

    size_t size() const { return items_.size(); }
    bool empty() const { return items_.empty(); }
    void reserve(size_t n) { items_.reserve(n); }
    void clear() { items_.clear(); }
    void pop_back() { items_.pop_back(); }

    const T& operator[](size_t i) const { return *items_[i]; }
    const T& at(size_t i) const { return *items_.at(i); }
    const T& front() const { return *items_.front(); }
    const T& back() const { return *items_.back(); }
    /// The element for writing: cloned first if another list shares it.
    T& edit(size_t i) {
        std::shared_ptr<const T>& p = items_[i];
        if (p.use_count() > 1) p = std::make_shared<T>(*p);
        // Every element was created non-const by this class and is now referenced only here.
        return const_cast<T&>(*p);
    }
    T& edit_back() { return edit(items_.size() - 1); }

    void push_back(T v) { items_.push_back(std::make_shared<T>(std::move(v))); }
    template <class... A>
    T& emplace_back(A&&... a) {
        auto p = std::make_shared<T>(std::forward<A>(a)...);
        T& ref = *p;
        items_.push_back(std::move(p));
        return ref;
    }
    /// Appends an element shared with another list (no copy).
    void push_shared(std::shared_ptr<const T> p) { items_.push_back(std::move(p)); }

    /// The element's identity: identical pointers mean identical contents.
    std::shared_ptr<const T> shared(size_t i) const { return items_[i]; }
    /// Moves elements [first, size()) to the end of `dst` without copying them.
    void move_tail_to(size_t first, CowList& dst) {
        for (size_t i = first; i < items_.size(); ++i) dst.items_.push_back(std::move(items_[i]));
        items_.resize(first < items_.size() ? first : items_.size());
    }
    /// Appends all of `src`'s elements (shared, not copied) and empties `src`.
    void append(CowList&& src) { src.move_tail_to(0, *this); }

    class const_iterator {
    public:
        using iterator_category = std::random_access_iterator_tag;
        using value_type = T;
        using difference_type = std::ptrdiff_t;
        using pointer = const T*;
        using reference = const T&;
        const_iterator() = default;
        explicit const_iterator(typename std::vector<std::shared_ptr<const T>>::const_iterator it) : it_(it) {}
        reference operator*() const { return **it_; }
        pointer operator->() const { return it_->get(); }
        const_iterator& operator++() { ++it_; return *this; }
        const_iterator operator++(int) { const_iterator t = *this; ++it_; return t; }
        const_iterator& operator+=(difference_type n) { it_ += n; return *this; }
        const_iterator operator+(difference_type n) const { return const_iterator(it_ + n); }
        difference_type operator-(const const_iterator& o) const { return it_ - o.it_; }
        bool operator==(const const_iterator& o) const { return it_ == o.it_; }
        bool operator!=(const const_iterator& o) const { return it_ != o.it_; }

    private:
        typename std::vector<std::shared_ptr<const T>>::const_iterator it_;
    };
    const_iterator begin() const { return const_iterator(items_.begin()); }
    const_iterator end() const { return const_iterator(items_.end()); }

private:
    std::vector<std::shared_ptr<const T>> items_;
};

}  // namespace ptcr
