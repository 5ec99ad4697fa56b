// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_STATECHART_STATE_HPP
#define SCLINT_BOOST_STATECHART_STATE_HPP

#include <boost/statechart/simple_state.hpp>

namespace boost
{
namespace statechart
{
template< class MostDerived,
          class Context,
          class InnerInitial = mpl::list<>,
          history_mode historyMode = has_no_history >
class state : public simple_state< MostDerived, Context, InnerInitial, historyMode >
{
  protected:
    // Only Boost makes one; user code passes it on to my_base.
    struct my_context
    {
      private:
        my_context();
    };

    typedef state my_base;

    state( my_context ctx );
    ~state();
};
}
}

#endif
