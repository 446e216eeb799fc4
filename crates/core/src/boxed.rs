//! [`BoxedTerms`]: a term set behind one pointer, so that every such set shares
//! one compiled solver.
//!
//! The solver monomorphises its pair loops for the concrete type of a term set:
//! the fastest loop, at the price of compiling the whole simulation again for
//! each new combination of terms. A `BoxedTerms` erases the combination: all of
//! them are the one type `BoxedTerms<D>`, compiled once, and each pair costs one
//! virtual call into the boxed set (whose own terms are fused as usual). It suits
//! tests and prototypes that try many term sets, where build time counts more
//! than speed; production runs keep the concrete sets.

use crate::dim::Dim;
use crate::term::{Shaped, Term};

/// A term set of dimension `D` behind one pointer (see the module docs).
pub struct BoxedTerms<D: Dim>(Box<dyn Term<D>>);

impl<D: Dim> BoxedTerms<D> {
    /// Boxes the term set `terms` (a term or a tuple of terms).
    pub fn new(terms: impl Term<D> + 'static) -> Self {
        BoxedTerms(Box::new(terms))
    }
}

crate::term_as!([] BoxedTerms<D>, |m| *m.0);

impl<D: Dim> Shaped<D> for BoxedTerms<D> {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::{Needs, TermClass, TermInfo};
    use crate::D2;
    use crate::{Context, Eos, LinearEos};

    struct Diffusive;
    impl Term<D2> for Diffusive {
        fn class(&self) -> TermClass {
            TermClass::Diffusive
        }
        fn needs(&self) -> Needs {
            Needs::RENORMALISATION
        }
        fn info(&self, _: &Context) -> Vec<TermInfo> {
            vec![TermInfo::new("diffusive")]
        }
    }

    #[test]
    fn a_boxed_set_answers_as_the_set_it_holds() {
        let b = BoxedTerms::<D2>::new(Diffusive);
        assert_eq!(Term::<D2>::class(&b), TermClass::Diffusive);
        assert_eq!(Term::<D2>::needs(&b), Needs::RENORMALISATION);
        assert_eq!(Term::<D2>::needs_standard(&b), Needs::NONE);
        let info = Term::<D2>::info(
            &b,
            &Context::new(
                0.1,
                0.2,
                Eos::Linear(LinearEos {
                    rho0: 1.0,
                    c0: 10.0,
                    background: 0.0,
                }),
                0.05,
            ),
        );
        assert_eq!(info.len(), 1);
        assert_eq!(info[0].name, "diffusive");
    }
}
