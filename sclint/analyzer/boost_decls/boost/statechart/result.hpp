// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_RESULT_HPP
#define SCLINT_BOOST_STATECHART_RESULT_HPP

namespace boost
{
namespace statechart
{
namespace detail
{
enum reaction_result
{
  no_reaction,
  do_forward_event,
  do_discard_event,
  do_defer_event,
  consumed
};

// Boost's result without NDEBUG: a class, copied the same way in a return statement.
class safe_reaction_result
{
  public:
    safe_reaction_result( const safe_reaction_result & other );
    ~safe_reaction_result();

  private:
    safe_reaction_result( reaction_result reactionResult );
    safe_reaction_result & operator=( const safe_reaction_result & );
};
}

typedef detail::safe_reaction_result result;
}
}

#endif
