pub mod cli;
pub mod outputs_doc;
