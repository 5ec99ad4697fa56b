// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_BIND_HPP
#define SCLINT_BOOST_BIND_HPP

namespace boost
{
template< int I > struct arg {};

namespace _bi
{
struct unspecified {};

// The bound arguments two template levels below the result, as in Boost's
// bind_t< R, F, list< value< A >... > >: sclint looks for events handed to a call
// only that deep, so an event bound here is not taken for one handed to bind's caller.
template< class T > class value;
template< class... A > class list_av;

template< class R, class F, class L >
class bind_t
{
  public:
    typedef R result_type;
    template< class... A > R operator()( A &&... a ) const;
};
}

template< class F, class... A >
_bi::bind_t< _bi::unspecified, F, _bi::list_av< _bi::value< A >... > > bind( F f, A... a );

namespace placeholders
{
constexpr arg< 1 > _1{};
constexpr arg< 2 > _2{};
constexpr arg< 3 > _3{};
}
}

// Boost 1.74 still declares the placeholders globally (deprecated) from this header.
using namespace boost::placeholders;

#endif
