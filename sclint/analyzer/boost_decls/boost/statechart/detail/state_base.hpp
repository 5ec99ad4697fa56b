// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_DETAIL_STATE_BASE_HPP
#define SCLINT_BOOST_STATECHART_DETAIL_STATE_BASE_HPP

namespace boost
{
namespace statechart
{
struct none {};

namespace detail
{
typedef unsigned char orthogonal_position_type;
typedef const void * id_type;

// What every state offers through a pointer to its base (Keyboard's state listing).
class state_base
{
  public:
    id_type dynamic_type() const;
    template< class CustomId > const CustomId * custom_dynamic_type_ptr() const;
    virtual const state_base * outer_state_ptr() const = 0;

  protected:
    state_base();
    virtual ~state_base();
};
}
}
}

#endif
