pub mod outputs_doc;
