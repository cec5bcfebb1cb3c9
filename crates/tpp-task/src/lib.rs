//! placeholder until the task layer lands
