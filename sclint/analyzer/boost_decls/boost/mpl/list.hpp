// sclint: declaration-only stand-in for Boost (see sclint/analyzer/boost_decls/README.md).
#ifndef SCLINT_BOOST_MPL_LIST_HPP
#define SCLINT_BOOST_MPL_LIST_HPP

#include <boost/mpl/aux_/na.hpp>

namespace boost
{
namespace mpl
{
// As Boost's preprocessed list: twenty parameters, the unused ones mpl_::na.
template<
      typename T0 = na, typename T1 = na, typename T2 = na, typename T3 = na, typename T4 = na
    , typename T5 = na, typename T6 = na, typename T7 = na, typename T8 = na, typename T9 = na
    , typename T10 = na, typename T11 = na, typename T12 = na, typename T13 = na, typename T14 = na
    , typename T15 = na, typename T16 = na, typename T17 = na, typename T18 = na, typename T19 = na
    >
struct list;

template< typename Dummy = na > struct list0;
template< typename T0 > struct list1;
template< typename T0, typename T1 > struct list2;
template< typename T0, typename T1, typename T2 > struct list3;
template< typename T0, typename T1, typename T2, typename T3 > struct list4;
template< typename T0, typename T1, typename T2, typename T3, typename T4 > struct list5;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5 > struct list6;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6 > struct list7;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7 > struct list8;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8 > struct list9;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9 > struct list10;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10 > struct list11;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11 > struct list12;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11, typename T12 > struct list13;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11, typename T12, typename T13 > struct list14;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11, typename T12, typename T13, typename T14 > struct list15;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11, typename T12, typename T13, typename T14, typename T15 > struct list16;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11, typename T12, typename T13, typename T14, typename T15, typename T16 > struct list17;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11, typename T12, typename T13, typename T14, typename T15, typename T16, typename T17 > struct list18;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11, typename T12, typename T13, typename T14, typename T15, typename T16, typename T17, typename T18 > struct list19;
template< typename T0, typename T1, typename T2, typename T3, typename T4, typename T5, typename T6, typename T7, typename T8, typename T9, typename T10, typename T11, typename T12, typename T13, typename T14, typename T15, typename T16, typename T17, typename T18, typename T19 > struct list20;
}
}

#endif
