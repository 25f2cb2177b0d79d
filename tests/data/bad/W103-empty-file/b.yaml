# nothing yet  <- W103
