// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_FUNCTION_HPP
#define SCLINT_BOOST_FUNCTION_HPP

namespace boost
{
template< class R >
class function0
{
  public:
    typedef R result_type;
    function0();
    template< class F > function0( F f );
    template< class F > function0 & operator=( F f );
    R operator()() const;
    bool empty() const;
    explicit operator bool() const;
};

template< class R, class T0 >
class function1
{
  public:
    typedef R result_type;
    function1();
    template< class F > function1( F f );
    template< class F > function1 & operator=( F f );
    R operator()( T0 a0 ) const;
    bool empty() const;
    explicit operator bool() const;
};

template< class R, class T0, class T1 >
class function2
{
  public:
    typedef R result_type;
    function2();
    template< class F > function2( F f );
    template< class F > function2 & operator=( F f );
    R operator()( T0 a0, T1 a1 ) const;
    bool empty() const;
    explicit operator bool() const;
};

template< class Signature > class function;

template< class R, class... Args >
class function< R( Args... ) >
{
  public:
    typedef R result_type;
    function();
    template< class F > function( F f );
    template< class F > function & operator=( F f );
    R operator()( Args... args ) const;
    bool empty() const;
    explicit operator bool() const;
};
}

#endif
