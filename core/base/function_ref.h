// A non-owning reference to a callable, for callbacks across a virtual interface (the media's
// majorant walks) without std::function's allocation or copy; the referee must outlive it,
// which holds for a callback passed down and used before the call returns.
#pragma once
#include <memory>
#include <type_traits>
#include <utility>

namespace pivol {

template <typename Signature>
class FunctionRef;

template <typename R, typename... Args>
class FunctionRef<R(Args...)> {
public:
    template <typename F, typename = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FunctionRef>>>
    FunctionRef(F&& f)  // NOLINT(google-explicit-constructor): a lambda converts as to std::function
        : m_callable(const_cast<void*>(static_cast<const void*>(std::addressof(f)))),
          m_call([](void* callable, Args... args) -> R {
              return (*static_cast<std::remove_reference_t<F>*>(callable))(std::forward<Args>(args)...);
          }) {}

    R operator()(Args... args) const { return m_call(m_callable, std::forward<Args>(args)...); }

private:
    void* m_callable;
    R (*m_call)(void*, Args...);
};

}  // namespace pivol
