//! Where statistics get their rows: a [`RowSource`] names its studies and yields the
//! observations of a selection, keyed and ordered by the grouping parameters. A database
//! is one (the storage layer implements it); code that only computes statistics, like
//! the papers' claims, takes any source and never sees SQL.

use crate::aggregate::{fold, Observation, QueryTable};
use crate::contacts::ContactGroup;
use crate::select::Selection;
use fbpack_kernel::param::Param;

/// A source of finished jobs' rows.
pub trait RowSource {
    /// Why reading failed.
    type Error;

    /// Where the rows come from, for messages (a database's path).
    fn origin(&self) -> String;

    /// The names of the studies it holds.
    fn study_names(&self) -> Result<Vec<String>, Self::Error>;

    /// One observation per selected finished job, keyed by the values of `by`, in
    /// ascending key order (`None` first).
    fn observations(&self, sel: &Selection, by: &[Param]) -> Result<Vec<Observation>, Self::Error>;

    /// The selected finished jobs folded per distinct value of `by`.
    fn table(&self, sel: &Selection, by: &[Param]) -> Result<QueryTable, Self::Error> {
        Ok(fold(by.to_vec(), self.observations(sel, by)?))
    }

    /// The stored analyses (contacts, crystal share) of the selected finished jobs
    /// folded per distinct value of `by`, only the groups with analyses; a source that
    /// stores none has none.
    fn analyses(&self, sel: &Selection, by: &[Param]) -> Result<Vec<ContactGroup>, Self::Error> {
        let _ = (sel, by);
        Ok(Vec::new())
    }
}
