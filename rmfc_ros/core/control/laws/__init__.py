"""One module per control law, each with a SPEC (base.ControllerSpec); the registry
(control.factory.controllers()) finds them here, so adding a law is adding a module
and its config/gains/<name>.yaml."""
