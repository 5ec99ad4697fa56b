// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_THREAD_THREAD_HPP
#define SCLINT_BOOST_THREAD_THREAD_HPP

namespace boost
{
class thread
{
  public:
    thread() noexcept;
    template< class F > explicit thread( F f );
    ~thread();
    void join();
    bool joinable() const noexcept;
    void detach();
};
}

#endif
