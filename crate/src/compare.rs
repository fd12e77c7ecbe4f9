//! The three COM generators side by side on the same footprints ([`compare`]): the page's
//! comparison table of the paper's `lq_servo`, Kajita's `preview` and the `exact` solution.

use crate::error::PlanError;
use crate::plan::{ControllerKind, Plan};
use crate::verify::Verification;
use crate::walk::{self, Metrics};

/// One controller's row of [`compare`]: its metrics and its multi-mass verification.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub metrics: Metrics,
    pub verification: Verification,
}

/// Plans the same footprints, robot and timing with each controller of [`ControllerKind::ALL`]
/// (the plan's weights, horizon, lead and verification settings), for the page's comparison
/// table. A controller whose walk is refused (say, the lagging LQ servo drives a joint past its
/// limit) has its error in its row.
pub fn compare(plan: &Plan) -> [(ControllerKind, Result<Comparison, PlanError>); 3] {
    ControllerKind::ALL.map(|kind| {
        let mut p = plan.clone();
        p.controller.kind = kind;
        let row = walk::plan(&p).map(|walk| Comparison {
            metrics: walk.metrics,
            verification: walk.verification,
        });
        (kind, row)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compare_runs_every_controller_in_order() {
        let plan = Plan::default();
        let rows = compare(&plan);
        for ((kind, row), expected) in rows.iter().zip(ControllerKind::ALL) {
            assert_eq!(*kind, expected);
            let mut p = plan.clone();
            p.controller.kind = expected;
            let walk = walk::plan(&p).unwrap();
            let row = row.as_ref().unwrap();
            assert_eq!(row.metrics, walk.metrics);
            assert_eq!(row.verification, walk.verification);
        }
        // The exact solution tracks the reference to rounding (user guide, Will it stay up?: < 1e-9 m).
        let exact = &rows[2].1.as_ref().unwrap().metrics;
        assert!(exact.max_zmp_error_m.iter().all(|e| *e < 1e-9), "{exact:?}");
        // On the default walk the paper's servo leaves the feet; preview and exact are stable.
        let stable = rows.map(|(_, r)| r.unwrap().verification.verdict.is_stable());
        assert_eq!(stable, [false, true, true]);
    }
}
