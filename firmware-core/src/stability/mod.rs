//! stability core: see the module docs of its submodules (work in progress).
