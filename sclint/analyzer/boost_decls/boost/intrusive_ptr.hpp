// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_INTRUSIVE_PTR_HPP
#define SCLINT_BOOST_INTRUSIVE_PTR_HPP

namespace boost
{
namespace detail
{
struct sp_empty {};
template< class Y, class T > struct sp_enable_if_convertible { typedef sp_empty type; };
}

// The constructors and conversions of Boost's, so that a call's argument is converted
// the same way (sclint reads the events handed to calls through those conversions).
template< class T >
class intrusive_ptr
{
  public:
    typedef T element_type;

    intrusive_ptr() noexcept;
    intrusive_ptr( T * p, bool add_ref = true );
    template< class U >
    intrusive_ptr( intrusive_ptr< U > const & rhs,
      typename detail::sp_enable_if_convertible< U, T >::type = detail::sp_empty() );
    intrusive_ptr( intrusive_ptr const & rhs );
    template< class U >
    intrusive_ptr( intrusive_ptr< U > && rhs,
      typename detail::sp_enable_if_convertible< U, T >::type = detail::sp_empty() ) noexcept;
    intrusive_ptr( intrusive_ptr && rhs ) noexcept;
    ~intrusive_ptr();

    template< class U > intrusive_ptr & operator=( intrusive_ptr< U > const & rhs );
    template< class U > intrusive_ptr & operator=( intrusive_ptr< U > && rhs ) noexcept;
    intrusive_ptr & operator=( intrusive_ptr const & rhs );
    intrusive_ptr & operator=( intrusive_ptr && rhs ) noexcept;
    intrusive_ptr & operator=( T * rhs );

    void reset();
    void reset( T * rhs );
    void reset( T * rhs, bool add_ref );
    T * get() const noexcept;
    T * detach() noexcept;
    T & operator*() const noexcept;
    T * operator->() const noexcept;
    explicit operator bool() const noexcept;
    void swap( intrusive_ptr & rhs ) noexcept;
};

template< class T, class U > bool operator==( intrusive_ptr< T > const & a, intrusive_ptr< U > const & b ) noexcept;
template< class T, class U > bool operator!=( intrusive_ptr< T > const & a, intrusive_ptr< U > const & b ) noexcept;
template< class T > T * get_pointer( intrusive_ptr< T > const & p ) noexcept;
}

#endif
